// Output that never leaves a half-written file: write to a temporary beside the target, then
// rename (atomic on POSIX file systems). Also a minimal CSV table used by every writer.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace wip {

// Writes `content` to `path` through `path.tmp.<pid>` and a rename. Throws std::runtime_error
// when the directory cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);
// Several outputs of one run, all or none: every file is written to its temporary first, then all
// are renamed; a failure before the renames leaves none of them.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

// Plain text for LaTeX's text mode (T1 encoding: <, >, | print as themselves): the one escaping
// of every user string that reaches LaTeX (titles, file names, messages). TeX's specials print as
// themselves (\input{x} is text, never a command), a control character (a newline) becomes a space,
// and a non-ASCII character '?' unless it is a letter T1 has (U+00C0 to U+00FF, UTF-8), so no
// string can run TeX code, read a file, or make pdflatex fail.
std::string TexText(const std::string& text);

// Judges an output file before any work: refuses (wip::invalid_argument naming `field`, e.g. "out")
// a path whose directory is missing or not writable, a directory, or a special file (a device, a
// FIFO: never replaced). A symlink is judged by its target, which WriteFileAtomically replaces
// in place of the link.
void RequireWritableFile(const std::string& field, const std::string& path);
// The same for an output directory (a report): it may exist as a directory, or be creatable.
void RequireWritableDirectory(const std::string& field, const std::string& path);

// The longest output path and name wip accepts: the system's (PATH_MAX 4096, NAME_MAX 255) less
// the room of the suffix its temporaries add (".tmp.PID", ".NAME.wip-new.PID").
inline constexpr size_t kMaxPathBytes = 4096 - 32;
inline constexpr size_t kMaxNameBytes = 255 - 32;
// Refuses (naming `field`) a path over kMaxPathBytes, or one with a name over kMaxNameBytes.
void RequirePathLength(const std::string& field, const std::string& path);
// Refuses (naming `field`, echoing `path`) an output whose temporary `probe` (a file, or a
// directory where `directory`) cannot be created: a /proc or read-only path that every other check
// passes. The probe is removed at once (a signal removes it too); an existing one is left alone.
void RequireCreatable(const std::string& field, const std::string& path, const std::string& probe,
                      bool directory);

// The file a path names: a symlink's final target, followed hop by hop (a dangling link names the
// file it would create).
std::string FinalTarget(const std::string& path);

// Refuses (naming the later field) two outputs of one run that are the same file, by any path.
// Each pair is {field, path}; empty paths are skipped.
void RequireDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// Reads a whole input file (a study, a robot): refuses, naming `field`, a missing or unreadable
// path, a directory, a special file, or a file over `max_bytes`.
std::string ReadTextFile(const std::string& field, const std::string& path,
                         size_t max_bytes = 1 << 20);

// A CSV table: header row, one column per quantity, numbers printed in their shortest round-trip
// form (exact), so the same inputs give byte-identical files.
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns, std::vector<std::string> provenance = {});
  void AddRow(const std::vector<double>& values);
  // A row whose cells are already formatted (labels, enums).
  void AddTextRow(const std::vector<std::string>& cells);
  size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  std::string ToString() const;
  void Write(const std::string& path) const { WriteFileAtomically(path, ToString()); }

 private:
  std::vector<std::string> columns_;
  std::vector<std::string> provenance_;  // written as leading "# ..." comment lines
  std::vector<std::string> rows_;
};

// A table streamed to its file as its rows are produced (constant memory), through a temporary
// beside the target that Commit() renames into place: a run that fails or is interrupted leaves
// no file. The format follows the path's extension: ".npy" is NumPy's binary format (a structured
// array of little-endian doubles, one field per column, that numpy.load and pandas read
// directly); any other, CSV with the provenance as "# " lines and numbers in their shortest
// round-trip form. Rows must have one value per column.
class TableWriter {
 public:
  enum class Format { kCsv, kNpy };
  static Format FormatOf(const std::string& path);  // by extension: .npy, else CSV

  TableWriter(const std::string& path, std::vector<std::string> columns,
              std::vector<std::string> provenance = {});
  ~TableWriter();
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;

  void AddRow(const double* values);  // columns().size() values
  void AddRow(const std::vector<double>& values);
  // Writes the end (the .npy header's row count), closes and renames; throws std::runtime_error
  // when the disk refuses (the temporary is removed).
  void Commit();
  long rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> columns_;
  long rows_ = 0;
};

// How every CSV spells a result that does not exist or could not be computed; the writers put it in
// explicitly, and a status column or the JSON's status field says why.
inline constexpr const char* kNone = "none";

// The shortest text that reads back as the same double (fmt's round-trip form, e.g. 0.2, not
// 0.20000000000000001); inf and -inf spelled out. NaN is written "nan": the report's plotted CSVs
// use NaN rows only as breaks between curves, which pgfplots reads as unbounded points.
std::string FormatNumber(double value);

}  // namespace wip
