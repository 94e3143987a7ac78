#include "wip/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "wip/cleanup.h"
#include "wip/error.h"
#include "wip/field_mention.h"

namespace wip {

namespace {

namespace fs = std::filesystem;

// The file a path names: a symlink's final target, followed hop by hop (a dangling link names
// the file it would create), so that the link is kept and its target replaced. A loop throws.
std::string Target(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  for (int hop = 0; hop < 40; ++hop) {
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw invalid_argument("out", fmt::format("'{}' is a loop of symbolic links: allowed a file path", path));
}

// The directory a new file or directory at `path` is created in.
fs::path ParentOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void RequireWritableParent(const std::string& field, const std::string& path) {
  const fs::path parent = ParentOf(path);
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw invalid_argument(field, fmt::format("{} = '{}': directory '{}' does not exist: allowed a "
                                              "path in an existing, writable directory",
                                              field, path, parent.string()));
  }
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    throw invalid_argument(field, fmt::format("{} = '{}': directory '{}' is not writable: allowed "
                                              "a path in an existing, writable directory",
                                              field, path, parent.string()));
  }
}

// A path as a message echoes it: whole when short, else its start, its end and its length.
std::string Shown(const std::string& path) {
  if (path.size() <= 80) return path;
  return fmt::format("{}...{} ({} bytes)", path.substr(0, 40), path.substr(path.size() - 20),
                     path.size());
}

// "cannot write PATH: REASON" from errno.
std::runtime_error CannotWrite(const std::string& path, int error) {
  return std::runtime_error(fmt::format("cannot write {}: {}", path, std::strerror(error)));
}

// Writes `content` whole to `file` (for `target`), every write and the close checked: a full disk
// or a quota fails here, never as a short file.
void WriteWhole(const std::string& file, const std::string& content, const std::string& target) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw CannotWrite(target, errno);
  for (size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw CannotWrite(target, error);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw CannotWrite(target, errno);
}

}  // namespace

void RequirePathLength(const std::string& field, const std::string& path) {
  const bool long_path = path.size() > kMaxPathBytes;
  bool long_name = false;
  for (const fs::path& part : fs::path(path)) {
    long_name = long_name || part.native().size() > kMaxNameBytes;
  }
  if (long_path || long_name) {
    throw invalid_argument(field, fmt::format("{} = '{}' is too long: allowed a path of at most {} "
                                              "bytes, each name in it at most {}",
                                              field, Shown(path), kMaxPathBytes, kMaxNameBytes));
  }
}

void RequireCreatable(const std::string& field, const std::string& path, const std::string& probe,
                      bool directory) {
  TemporaryGuard guard(probe);  // removed at once, or by a signal
  const int made = directory ? ::mkdir(probe.c_str(), 0700)
                             : ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  const int error = errno;
  if (made >= 0 && !directory) ::close(made);
  if (made < 0 && error != EEXIST) {
    guard.Release();  // nothing was made: nothing of anyone's is removed
    throw invalid_argument(field, fmt::format("{} = '{}': {} cannot be created there ({}): allowed "
                                              "a path where files can be created",
                                              field, Shown(path), directory ? "a directory" : "a file",
                                              std::strerror(error)));
  }
  if (made < 0) guard.Release();  // someone else's
}

std::string FinalTarget(const std::string& path) { return Target(path); }

void RequireDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (outputs[i].second.empty() || outputs[j].second.empty()) continue;
      std::error_code ec;
      const fs::path a = fs::weakly_canonical(fs::absolute(Target(outputs[i].second)), ec);
      const fs::path b = fs::weakly_canonical(fs::absolute(Target(outputs[j].second)), ec);
      if (a == b) {
        throw invalid_choice(outputs[i].first,
                             fmt::format("{} = '{}' is the file {} writes too: allowed a path of "
                                         "its own", outputs[i].first, outputs[i].second,
                                         FieldMention(outputs[j].first)));
      }
    }
  }
}

std::string ReadTextFile(const std::string& field, const std::string& path, size_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  auto refuse = [&](const std::string& why) {
    return invalid_argument(field, fmt::format("{} = '{}' {}: allowed a readable regular file",
                                               field, path, why));
  };
  if (path.empty()) throw refuse("is empty");
  if (ec || !fs::exists(st)) throw refuse("does not exist");
  if (fs::is_directory(st)) throw refuse("is a directory");
  if (!fs::is_regular_file(st)) throw refuse("is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw refuse("cannot be read");
  if (size > max_bytes) {
    throw refuse(fmt::format("has {} bytes, more than the {} allowed", size, max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw refuse("cannot be read");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<size_t>(in.gcount()) != size) throw refuse("cannot be read");
  return text;
}

void RequireWritableFile(const std::string& field, const std::string& path) {
  if (path.empty()) {
    throw invalid_argument(field, fmt::format("{} = '' is empty: allowed a file path", field));
  }
  RequirePathLength(field, path);
  std::string target;
  try {
    target = Target(path);
  } catch (const invalid_argument& e) {
    throw invalid_argument(field, fmt::format("{} = {}", field, e.what()));
  }
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) {
      throw invalid_argument(field, fmt::format("{} = '{}' is a directory: allowed a file path",
                                                field, path));
    }
    if (!fs::is_regular_file(st)) {
      throw invalid_argument(field, fmt::format("{} = '{}' is a special file (device, FIFO or "
                                                "socket): allowed a regular file path",
                                                field, path));
    }
  }
  RequireWritableParent(field, target);
  RequirePathLength(field, target);
  // What WriteFileAtomically and TableWriter create (a /proc path passes every check above).
  RequireCreatable(field, path, fmt::format("{}.tmp.{}", target, static_cast<long>(::getpid())),
                   false);
}

void RequireWritableDirectory(const std::string& field, const std::string& given) {
  if (given.empty()) {
    throw invalid_argument(field, fmt::format("{} = '' is empty: allowed a directory path", field));
  }
  std::string path = given;  // "new/" is the directory "new"
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) {
      throw invalid_argument(field, fmt::format("{} = '{}' exists and is not a directory: allowed "
                                                "a directory path", field, path));
    }
    if (::access(path.c_str(), W_OK | X_OK) != 0) {
      throw invalid_argument(field, fmt::format("{} = '{}' is not writable: allowed a writable "
                                                "directory", field, path));
    }
    return;
  }
  RequireWritableParent(field, path);
}

void WriteFileAtomically(const std::string& requested, const std::string& content) {
  WriteFilesAtomically({{requested, content}});
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  // Every temporary is guarded (cleanup.h): an exception or a signal removes them all.
  std::vector<std::unique_ptr<TemporaryGuard>> temporaries;
  std::vector<std::string> targets;
  for (const auto& [requested, content] : files) {
    const std::string path = Target(requested);
    temporaries.push_back(std::make_unique<TemporaryGuard>(
        fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()))));
    targets.push_back(path);
    WriteWhole(temporaries.back()->path(), content, path);
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    const std::string& tmp = temporaries[i]->path();
    if (std::rename(tmp.c_str(), targets[i].c_str()) != 0) {
      throw std::runtime_error(fmt::format("cannot rename {} to {}", tmp, targets[i]));
    }
    temporaries[i]->Release();
  }
}

namespace {

// The length of the UTF-8 sequence at s[i] when it encodes a letter that T1's utf8 input defines
// (U+00C0 to U+00FF less the signs U+00D7 and U+00F7: two bytes, C3 80 to C3 BF); 0 otherwise.
size_t T1Letter(const std::string& s, size_t i) {
  if (i + 1 >= s.size() || static_cast<unsigned char>(s[i]) != 0xC3) return 0;
  const auto next = static_cast<unsigned char>(s[i + 1]);
  if (next < 0x80 || next > 0xBF || next == 0x97 || next == 0xB7) return 0;
  return 2;
}

}  // namespace

std::string TexText(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    const auto byte = static_cast<unsigned char>(ch);
    if (ch == '_' || ch == '&' || ch == '%' || ch == '#' || ch == '$' || ch == '{' || ch == '}') {
      out += '\\';
      out += ch;
    } else if (ch == '^') {
      out += "\\textasciicircum{}";
    } else if (ch == '~') {
      out += "\\textasciitilde{}";
    } else if (ch == '\\') {
      out += "\\textbackslash{}";
    } else if (byte < 0x20 || byte == 0x7f) {
      out += ' ';  // a newline would end a comment line or a paragraph; TeX refuses the others
    } else if (byte >= 0x80) {
      const size_t n = T1Letter(s, i);
      if (n > 0) {
        out.append(s, i, n);
        i += n - 1;
        continue;
      }
      out += '?';  // a character pdflatex has no glyph for (one '?' for its bytes), invalid UTF-8
      while (byte >= 0xC0 && i + 1 < s.size() &&
             (static_cast<unsigned char>(s[i + 1]) & 0xC0) == 0x80) {
        ++i;
      }
    } else {
      out += ch;
    }
  }
  return out;
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

CsvTable::CsvTable(std::vector<std::string> columns, std::vector<std::string> provenance)
    : columns_(std::move(columns)), provenance_(std::move(provenance)) {}

void CsvTable::AddRow(const std::vector<double>& values) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(FormatNumber(v));
  AddTextRow(cells);
}

void CsvTable::AddTextRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_.size()) {
    throw std::logic_error(fmt::format("CSV row has {} cells, table has {} columns", cells.size(),
                                       columns_.size()));
  }
  rows_.push_back(fmt::format("{}", fmt::join(cells, ",")));
}

std::string CsvTable::ToString() const {
  std::string out;
  for (const auto& line : provenance_) out += "# " + line + "\n";
  out += fmt::format("{}\n", fmt::join(columns_, ","));
  for (const auto& row : rows_) out += row + "\n";
  return out;
}

// ---- TableWriter ----------------------------------------------------------------------------

struct TableWriter::Impl {
  Format format = Format::kCsv;
  std::string target;
  TemporaryGuard temporary;
  std::FILE* file = nullptr;
  long header_bytes = 0;  // .npy: the header's fixed length, rewritten with the row count
  fmt::memory_buffer line;
  std::vector<char> buffer = std::vector<char>(1 << 20);

  Impl(Format f, std::string t)
      : format(f), target(std::move(t)),
        temporary(fmt::format("{}.tmp.{}", target, static_cast<long>(::getpid()))) {}
  ~Impl() {
    if (file) std::fclose(file);
  }
  void Write(const void* data, size_t n) {
    if (std::fwrite(data, 1, n, file) != n) throw CannotWrite(target, errno);
  }
};

namespace {

// The .npy header (format 1.0): the structured dtype of the columns and the shape (rows,), padded
// with spaces so that magic, version, length and header end on a 64-byte boundary; the row count
// is written with a fixed width so that Commit can rewrite it in place.
std::string NpyHeader(const std::vector<std::string>& columns, long rows) {
  std::string descr = "[";
  for (const std::string& c : columns) descr += fmt::format("('{}', '<f8'), ", c);
  descr += "]";
  std::string dict = fmt::format("{{'descr': {}, 'fortran_order': False, 'shape': ({:>20},), }}",
                                 descr, rows);
  const size_t unpadded = 10 + dict.size() + 1;  // magic 6, version 2, length 2, dict, '\n'
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  if (dict.size() > 65535) {  // format 1.0's header length is 16 bits
    throw std::logic_error(fmt::format(".npy header of {} bytes exceeds format 1.0", dict.size()));
  }
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  const auto len = static_cast<uint16_t>(dict.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  return out + dict;
}

}  // namespace

TableWriter::Format TableWriter::FormatOf(const std::string& path) {
  return fs::path(path).extension() == ".npy" ? Format::kNpy : Format::kCsv;
}

TableWriter::TableWriter(const std::string& path, std::vector<std::string> columns,
                         std::vector<std::string> provenance)
    : columns_(std::move(columns)) {
  impl_ = std::make_unique<Impl>(FormatOf(path), Target(path));
  impl_->file = std::fopen(impl_->temporary.path().c_str(), "wb");
  if (!impl_->file) throw CannotWrite(impl_->target, errno);
  std::setvbuf(impl_->file, impl_->buffer.data(), _IOFBF, impl_->buffer.size());
  if (impl_->format == Format::kNpy) {
    const std::string header = NpyHeader(columns_, 0);
    impl_->header_bytes = static_cast<long>(header.size());
    impl_->Write(header.data(), header.size());
    return;
  }
  std::string head;
  for (const auto& line : provenance) head += "# " + line + "\n";
  head += fmt::format("{}\n", fmt::join(columns_, ","));
  impl_->Write(head.data(), head.size());
}

TableWriter::~TableWriter() = default;

void TableWriter::AddRow(const double* values) {
  if (!impl_->file) throw std::logic_error("TableWriter::AddRow after Commit");
  ++rows_;
  const size_t n = columns_.size();
  if (impl_->format == Format::kNpy) {
    static_assert(sizeof(double) == 8, "the .npy columns are '<f8'");
    impl_->Write(values, n * sizeof(double));  // x86-64 and AArch64 Linux are little-endian
    return;
  }
  fmt::memory_buffer& line = impl_->line;
  line.clear();
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) line.push_back(',');
    const double v = values[i];
    if (std::isnan(v)) {
      fmt::format_to(std::back_inserter(line), "nan");
    } else if (std::isinf(v)) {
      fmt::format_to(std::back_inserter(line), "{}", v > 0 ? "inf" : "-inf");
    } else {
      fmt::format_to(std::back_inserter(line), "{}", v);
    }
  }
  line.push_back('\n');
  impl_->Write(line.data(), line.size());
}

void TableWriter::AddRow(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::logic_error(fmt::format("table row has {} values, table has {} columns",
                                       values.size(), columns_.size()));
  }
  AddRow(values.data());
}

void TableWriter::Commit() {
  if (!impl_->file) throw std::logic_error("TableWriter::Commit twice");
  if (impl_->format == Format::kNpy) {
    const std::string header = NpyHeader(columns_, rows_);
    if (static_cast<long>(header.size()) != impl_->header_bytes || std::fflush(impl_->file) != 0 ||
        std::fseek(impl_->file, 0, SEEK_SET) != 0) {
      throw CannotWrite(impl_->target, errno);
    }
    impl_->Write(header.data(), header.size());
  }
  const int closed = std::fclose(impl_->file);
  impl_->file = nullptr;
  if (closed != 0) throw CannotWrite(impl_->target, errno);
  const std::string& tmp = impl_->temporary.path();
  if (std::rename(tmp.c_str(), impl_->target.c_str()) != 0) {
    throw std::runtime_error(fmt::format("cannot rename {} to {}", tmp, impl_->target));
  }
  impl_->temporary.Release();
}

}  // namespace wip
