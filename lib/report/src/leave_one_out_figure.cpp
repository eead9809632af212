#include "cablelash/report/leave_one_out_figure.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"

namespace cablelash {

namespace {

double number_at(const nlohmann::json& o, const char* key, const std::string& where) {
  if (!o.is_object() || !o.contains(key) || !o.at(key).is_number())
    throw DataError(where + ": \"" + key + "\" is missing or not a number");
  const double x = o.at(key).get<double>();
  if (!std::isfinite(x) || (x < 0.0 && std::string(key) != "mean"))
    throw DataError(where + ": \"" + key + "\" must be a finite number" + (std::string(key) != "mean" ? " >= 0" : "") +
                    ", got " + message_number(x));
  return x;
}

std::string text_at(const nlohmann::json& o, const char* key, const std::string& where) {
  if (!o.contains(key) || !o.at(key).is_string()) throw DataError(where + ": \"" + key + "\" is missing or not text");
  return o.at(key).get<std::string>();
}

}  // namespace

LeaveOneOutInput read_leave_one_out_input(const std::string& path) {
  const nlohmann::json doc = parse_json_strict(read_file(path), path);
  const std::string where = quote_for_message(path, 200);
  if (!doc.is_object() || !doc.contains("leave_one_out") || !doc.at("leave_one_out").is_object())
    throw DataError(where + ": \"leave_one_out\" missing: give the JSON of `cablelash validate --leave-one-out ... -o FILE`");
  const nlohmann::json& l = doc.at("leave_one_out");
  LeaveOneOutInput in;
  in.path = path;
  in.model = text_at(l, "model", where + ": leave_one_out");
  in.offset = text_at(l, "offset", where + ": leave_one_out");
  in.unit = text_at(l, "unit", where + ": leave_one_out");
  in.mean_rms = number_at(l, "mean_rms", where + ": leave_one_out");
  in.worst_rms = number_at(l, "worst_rms", where + ": leave_one_out");
  if (!l.contains("logs") || !l.at("logs").is_array() || l.at("logs").empty())
    throw DataError(where + ": leave_one_out.logs is missing or empty");
  const nlohmann::json& logs = l.at("logs");
  if (logs.size() > 1000) throw DataError(where + ": leave_one_out.logs has " + std::to_string(logs.size()) + " logs; at most 1000 are drawn");
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const std::string at = where + ": leave_one_out.logs[" + std::to_string(i) + "]";
    const std::string log = text_at(logs[i], "log", at);
    in.logs.push_back(quote_for_message(std::filesystem::path(log).stem().string(), 40));
    in.rms.push_back(number_at(logs[i], "rms", at));
    in.mean.push_back(number_at(logs[i], "mean", at));
    in.about_mean.push_back(number_at(logs[i], "rms_about_mean", at));
  }
  return in;
}

plot::Figure leave_one_out_figure(const LeaveOneOutInput& in) {
  plot::Figure f;
  f.title = "Leave one log out: the joint " + quote_for_message(in.model, 40) + " of the other logs on each, offset " +
            quote_for_message(in.offset, 40);
  f.caption = "rms of model + offset − measured [" + in.unit + "]; mean " + format_significant(in.mean_rms, 3) +
              ", worst " + format_significant(in.worst_rms, 3) + " " + in.unit;
  plot::Panel& p = f.panels.emplace_back();
  p.x.categories = in.logs;
  p.x.lo = -0.6;
  p.x.hi = static_cast<double>(in.logs.size()) - 0.4;
  p.x.label = "log left out";
  p.y.label = "error [" + in.unit + "]";
  p.y.lo = 0.0;
  // One bar per log, centred on its tick (the gaps are bins of height 0).
  plot::Bars bars;
  bars.label = "rms";
  for (std::size_t i = 0; i < in.logs.size(); ++i) {
    const double c = static_cast<double>(i);
    if (i == 0) bars.edges.push_back(c - 0.3);
    bars.edges.push_back(c + 0.3);
    bars.heights.push_back(in.rms[i]);
    if (i + 1 < in.logs.size()) {
      bars.edges.push_back(c + 0.7);
      bars.heights.push_back(0.0);
    }
  }
  p.bars.push_back(bars);
  plot::Markers offset, shape;
  offset.label = "|mean| (offset)";
  offset.shape = plot::MarkerShape::diamond;
  offset.colour = plot::palette(4);
  shape.label = "rms about the mean (shape)";
  shape.shape = plot::MarkerShape::circle;
  shape.colour = plot::palette(1);
  for (std::size_t i = 0; i < in.logs.size(); ++i) {
    offset.x.push_back(static_cast<double>(i));
    offset.y.push_back(std::abs(in.mean[i]));
    shape.x.push_back(static_cast<double>(i));
    shape.y.push_back(in.about_mean[i]);
  }
  p.markers.push_back(offset);
  p.markers.push_back(shape);
  plot::RefLine mean;
  mean.value = in.mean_rms;
  p.lines.push_back(mean);
  p.legend = plot::LegendPlace::below;
  return f;
}

}  // namespace cablelash
