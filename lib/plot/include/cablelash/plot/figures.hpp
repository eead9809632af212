#pragma once
// The report's figures, each built from plain values (whoever reads the files fills
// these in): the paper's Fig. 2 (inverse characteristics), Fig. 5 (backlash loop,
// tracking errors with a zoom), Fig. 7 (RLS estimates; error and estimates of an adaptive run), and the sweep's heatmaps.
// Every function returns a Figure (figure.hpp) ready for encode_figure().
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/plot/figure.hpp"

namespace cablelash::plot {

/// One named curve over time (or over any x).
struct NamedSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

/// The colour and dash of an inverse by name, the same in every figure:
/// none black solid, exact vermillion dashed, zhou sky blue dotted, smooth blue
/// dash-dot, anything else (a best smooth, say) bluish green solid.
void style_series_for_inverse(Series& s, const std::string& name);

// --- 1. The backlash loop (paper Fig. 5(a), 7(b)) ---------------------------------
struct LoopData {
  std::vector<double> v;              //!< [input unit] motor side
  std::vector<double> u;              //!< [output unit] output side
  std::vector<std::int8_t> motion;    //!< per sample: +1 moving up, -1 down, 0 still (may be empty)
  std::optional<BacklashParams> params;  //!< the identified B, drawn over the data
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  std::string title = "Backlash loop";
};
[[nodiscard]] Figure backlash_loop_figure(const LoopData& data);

// --- 1b. Several models' loops over the measured one, and a PI's weights --------------
struct ModelLoopsData {
  std::vector<double> v;              //!< [input unit] the log's input
  std::vector<double> u;              //!< [output unit] its measured output
  std::vector<NamedSeries> models;    //!< each model's simulated output (y) over v (x), from the log's first output
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  std::string title = "Hysteresis loops: measured and each model";
};
/// The measured loop (grey) and each model's simulated loop over it, one colour each.
/// DataError naming the series whose length is not the log's.
[[nodiscard]] Figure model_loops_figure(const ModelLoopsData& data);

struct PiWeightsData {
  std::vector<double> thresholds;     //!< [input unit] r_i
  std::vector<double> weights;        //!< [output unit / input unit] w_i
  std::vector<double> weight_errors;  //!< [output unit / input unit] standard errors (may be empty)
  double linear_gain = 0.0;           //!< [output unit / input unit] g
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  std::string title = "Prandtl–Ishlinskii weights over the thresholds";
};
/// A stem per play operator: w_i at r_i (±1 standard error where given), the linear gain
/// and the total slope in the caption. DataError for lengths that differ.
[[nodiscard]] Figure pi_weights_figure(const PiWeightsData& data);

// --- 2. Tracking error of several inverses, zoomed at a direction change (Fig. 5(b), (c))
struct TrackingData {
  std::vector<NamedSeries> errors;    //!< x = t [s], y = u_d − u [unit], label = the inverse
  std::optional<double> zoom_centre;  //!< [s] a direction change of u_d; none: no zoom panel
  double zoom_half_width = 1.0;       //!< [s]
  std::string unit = "deg";
  std::string title = "Tracking error";
};
[[nodiscard]] Figure tracking_error_figure(const TrackingData& data);

/// Motor command and actual motor angle over time, one panel per inverse (the actuator's
/// effort: where it saturates, the motor lags the command).
struct MotorRun {
  std::string label;
  std::vector<double> t;              //!< [s]
  std::vector<double> command;        //!< [unit] v
  std::vector<double> motor;          //!< [unit] θm
};
struct MotorData {
  std::vector<MotorRun> runs;
  std::optional<double> t0, t1;       //!< [s] time window shown (default: all)
  std::string unit = "deg";
  std::string title = "Motor command and motor angle";
};
[[nodiscard]] Figure motor_effort_figure(const MotorData& data);

// --- 3. RLS estimates with ±2σ bands and the covariance trace (Fig. 7(d)) ----------
struct RlsTraceData {
  std::vector<double> t, m, c_r, c_l, covariance_trace;
  std::vector<double> sd_m, sd_c_r, sd_c_l;  //!< standard deviations per sample; empty: no bands
  std::optional<BacklashParams> reference;   //!< a batch estimate, drawn as dashed lines
  std::string reference_label = "batch";     //!< what the reference is
  std::string estimate_label = "RLS";        //!< what each point is ("RLS", "window")
  std::string time_label = "time [s]";       //!< the x axis (a windowed trace: the window's end)
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  std::string title = "Recursive least squares estimates";
};
[[nodiscard]] Figure rls_trace_figure(const RlsTraceData& data);

// --- 3b. Adaptive compensation over time (paper Fig. 7(c), (d)) -----------------------
/// The inverse's estimate over time, as the adaptive loop used it.
struct AdaptiveEstimates {
  std::vector<double> t;                        //!< [s]
  std::vector<double> m;                        //!< [output unit / input unit]
  std::vector<double> c_r, c_l;                 //!< [input unit]
  std::vector<double> m_2sigma, c_r_2sigma, c_l_2sigma;  //!< two standard deviations; empty: no bands
  /// Per time: 1 where the RLS estimate was the inverse's (bands drawn only there: a held
  /// estimate is not the one the 2σ belong to); empty: everywhere.
  std::vector<std::uint8_t> accepted;
  /// A PI inverse's estimates instead of m, c_r, c_l (those then empty): one series per
  /// weight w_i (of threshold r_i), the linear gain g and the offset d, their 2σ (empty: none).
  std::vector<double> thresholds;               //!< [input unit] r_1..r_K
  std::vector<std::vector<double>> w;           //!< [output unit / input unit] K series over t
  std::vector<double> g;                        //!< [output unit / input unit]
  std::vector<double> d;                        //!< [output unit]
  std::vector<std::vector<double>> w_2sigma;
  std::vector<double> g_2sigma, d_2sigma;
  std::string input_unit = "deg", output_unit = "deg";
  [[nodiscard]] bool pi() const noexcept { return !w.empty(); }
};
struct AdaptiveRunData {
  /// x = t [s], y = u_d − u [unit]; label "none…", "…RLS…" or an inverse (style_series_for_inverse).
  std::vector<NamedSeries> errors;
  std::optional<AdaptiveEstimates> estimates;   //!< none: the figure is the error panel only
  std::optional<BacklashParams> reference;      //!< a fixed inverse's B, dotted in the estimate panels
  std::string reference_label = "fixed inverse";
  std::string unit = "deg";
  std::string title = "Adaptive compensation: tracking error and the inverse's estimates";
  std::string caption;
};
/// Top: the error of each run; below: c_r, c_l (±2σ) and m of the estimates, on one time axis
/// (a PI's: the weights w_i, one line each labelled by its threshold, then g, then d).
/// DataError naming the series for mismatched lengths or no runs.
[[nodiscard]] Figure adaptive_figure(const AdaptiveRunData& data);

// --- 4. Sweep heatmaps over ζ and ω --------------------------------------------------
struct SweepPointMark {
  double zeta = 0.0;   //!< [-]
  double omega = 0.0;  //!< [rad/s]
};
struct SweepGridData {
  std::vector<double> zeta;           //!< [-] ny increasing grid values
  std::vector<double> omega;          //!< [rad/s] nx increasing grid values
  std::vector<double> max_error;      //!< [unit] ny * nx, row = ζ index (NaN: failed run)
  std::vector<double> rms_error;      //!< [unit] ny * nx
  std::vector<std::uint8_t> saturated;//!< ny * nx, 1 where the actuator hit its limit (may be empty)
  std::vector<double> best_lambda;    //!< [-] ny * nx, an adaptive sweep's best λ per cell (may be empty: no panel)
  bool log_zeta = false, log_omega = false;
  std::optional<SweepPointMark> best, refined, paper;
  std::string caption;                //!< the baselines' values, say
  std::string unit = "deg";
  std::string title = "Smooth inverse over ζ and ω";
  /// The error maps' colour scale: "auto" (log where the finite positive errors span more
  /// than two decades, so the good cells are not all one shade), "lin" or "log".
  std::string colour_scale = "auto";
};
/// Whether an error map with `values` is coloured on log10 under `colour_scale`.
[[nodiscard]] bool log_colour_for(const std::vector<double>& values, const std::string& colour_scale);
[[nodiscard]] Figure sweep_heatmap_figure(const SweepGridData& data);

// --- 4b. The cross-validation matrix (validate --cross) -----------------------------
struct CrossMatrixData {
  std::vector<std::string> fitted_on;  //!< the rows: the log each fit was made on
  std::vector<std::string> scored_on;  //!< the columns: the log each fit was scored on
  std::vector<double> rms;             //!< [unit] rows * columns, row by row: rms[i * columns + j]
  std::string unit = "deg";            //!< the output's unit
  std::string title = "Cross validation: each log's fit scored on every log";
  std::string caption;
  std::string colour_scale = "auto";   //!< as the sweep's maps: auto | lin | log
};
/// One heatmap, rows fitted on (top to bottom in the given order) × columns scored on,
/// coloured by the rms (viridis, as the sweep's maps) with each value written in its cell
/// (3 significant digits) and the diagonal (in-sample) framed. DataError for a matrix
/// whose size is not rows × columns.
[[nodiscard]] Figure cross_validation_figure(const CrossMatrixData& data);

// --- 5. Desired trajectory and output, error on the right axis ----------------------
struct TrajectoryData {
  std::vector<double> t, desired, output;
  std::string unit = "deg";
  std::string title = "Desired and measured output";
};
[[nodiscard]] Figure trajectory_figure(const TrajectoryData& data);

// --- 6. Inverse characteristics on one triangle cycle (paper Fig. 2) --------------
struct InverseCurvesData {
  std::vector<double> u_d;            //!< [output unit] desired output over one cycle
  std::vector<NamedSeries> commands;  //!< x ignored (u_d is the x), y = v [input unit]
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  std::string title = "Backlash inverses on one triangle cycle";
};
[[nodiscard]] Figure inverse_characteristics_figure(const InverseCurvesData& data);

// --- 7. Residuals of the identification ---------------------------------------------
struct ResidualData {
  std::vector<double> t;              //!< [s]
  std::vector<double> residual;       //!< [output unit] u − B(v)
  std::string unit = "deg";
  std::string title = "Identification residuals u − B(v)";
};
[[nodiscard]] Figure residuals_figure(const ResidualData& data);

/// Histogram of the finite values: `bins` equal bins over [min, max] (0: Freedman–Diaconis,
/// between 10 and 80). Returns edges (bins + 1) and counts.
struct Histogram {
  std::vector<double> edges, counts;
};
[[nodiscard]] Histogram histogram(const std::vector<double>& values, std::size_t bins = 0);

}  // namespace cablelash::plot
