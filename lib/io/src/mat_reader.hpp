#pragma once
// Internal to cablelash::io: MATLAB logs (.mat v5 and v7.3) read as the CSV reader's
// table, so every command that reads a log through read_csv, read_csv_header or
// CsvInput reads them too (docs/matlab.md). matio (libmatio, HDF5 for v7.3) stays
// private to this module; a build without it refuses .mat files with a message.
//
// A column is a numeric variable of N x 1 or 1 x N, chosen by its name ("Stroke"), or
// column k (1-based, as MATLAB counts) of an N x K matrix ("markers[2]"). An all-digit
// spec that is no variable's name chooses by position in the column list (as a CSV
// chooses its k-th column). Integer, single and double classes become doubles exactly.
#include <string>
#include <string_view>
#include <vector>

#include "cablelash/io/csv_reader.hpp"

namespace cablelash::mat_internal {

/// The first bytes of a MAT v5 or v7.3 file: its 116-byte text begins "MATLAB 5.0
/// MAT-file" or "MATLAB 7.3 MAT-file" (what MATLAB, Octave, scipy and matio write), or its
/// 128-byte header ends in version 0x0100/0x0200 and the endian mark "IM"/"MI".
[[nodiscard]] bool starts_like_mat(std::string_view first_bytes);

/// Whether `path` is read as a MAT file: its name ends in ".mat" (any case), or it is a
/// regular file whose first bytes are a MAT header.
[[nodiscard]] bool is_mat_path(const std::string& path);

/// The columns a MAT file offers, in the file's order: each numeric vector's name, and
/// "name[1]" .. "name[K]" for each numeric N x K matrix.
[[nodiscard]] std::vector<std::string> read_mat_header(const std::string& path);

/// The chosen columns of the MAT file at `path` as a CsvTable (format LogFormat::mat;
/// the header is read_mat_header's list, positions are 1-based in it). DataError naming
/// the file and variable for a non-numeric, complex, sparse or 3-D variable, a matrix
/// chosen without a column, columns of different lengths, a missing variable (listing the
/// columns), a NaN or infinity, a malformed or truncated file; InputError if it cannot be
/// opened. `options.min_rows` as for a CSV; the delimiter and comment are not used.
[[nodiscard]] CsvTable read_mat(const std::string& path, const std::vector<ColumnSelector>& columns,
                                const CsvReadOptions& options);

}  // namespace cablelash::mat_internal
