#pragma once
// Output files written whole or not at all, for the examples.
//
// A regular output (or a path that does not exist yet) is written to a temporary file in
// the same folder; every write and the close are checked; then the temporary file is
// renamed over the target, so an existing output is replaced atomically and a failed or
// interrupted run leaves the previous file (or none), never a file cut short. Scripts
// that rerun need no --force.
// A non-regular target (/dev/full, /dev/stdout, a pipe) cannot be renamed over: it is
// written in place, every write checked.
// A long run may stream: its finished frames go to OUT.partial (flushed and checked after
// every frame), renamed to OUT when the run completes, so an interruption keeps what was
// done in OUT.partial and leaves OUT as it was.
// refuse_overlap() rejects an output path inside an input folder or equal to a file the
// run reads (an output must never replace the data it is computed from).
// Errors are std::runtime_error naming the file.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace articulate::io {

namespace detail {

[[noreturn]] inline void output_fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("'" + path + "': " + what);
}

/// The path made absolute and free of "." / ".." and symbolic links where it exists.
inline std::filesystem::path resolved(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal() : p;
}

}  // namespace detail

/// Throws unless `output` differs from every file in `reads` and lies outside every folder
/// in `read_folders` (compared after resolving "..", "." and symbolic links; empty
/// entries are skipped).
inline void refuse_overlap(const std::string& output, const std::vector<std::string>& reads,
                           const std::vector<std::string>& read_folders = {}) {
  const auto out = detail::resolved(output);
  for (const auto& r : reads)
    if (!r.empty() && detail::resolved(r) == out)
      detail::output_fail(output, "is a file this run reads (" + r + "); choose another output");
  for (const auto& folder : read_folders) {
    if (folder.empty()) continue;
    const auto dir = detail::resolved(folder);
    const auto relative = out.lexically_relative(dir);
    if (!relative.empty() && *relative.begin() != ".." && relative != ".")
      detail::output_fail(output,
                          "lies inside the input folder '" + folder + "'; write outputs elsewhere");
    if (out == dir) detail::output_fail(output, "is the input folder '" + folder + "'");
  }
}

/// One output file, written through stream() and made visible by commit() (see the file
/// comment). Destroyed without commit(), it removes its temporary file (a streaming
/// output keeps OUT.partial: the frames finished so far).
class atomic_output {
 public:
  /// `stream_partial`: write to OUT.partial, kept on interruption (long runs).
  explicit atomic_output(std::string target, bool stream_partial = false)
      : target_(std::move(target)), partial_(stream_partial) {
    namespace fs = std::filesystem;
    if (target_.empty()) detail::output_fail(target_, "an output path is empty");
    std::error_code ec;
    const fs::file_status status = fs::status(target_, ec);
    if (fs::is_directory(status))
      detail::output_fail(target_, "is a directory, expected an output file");
    in_place_ = fs::exists(status) && !fs::is_regular_file(status);
    if (in_place_) {
      temporary_ = target_;
    } else if (partial_) {
      temporary_ = target_ + ".partial";
    } else {
      const fs::path t(target_);
      std::string name(1, '.');
      name.append(t.filename().string());
      name.append(".tmp.");
      name.append(std::to_string(static_cast<long long>(::getpid())));
      temporary_ = (t.parent_path() / name).string();
    }
    out_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!out_)
      detail::output_fail(in_place_ ? target_ : temporary_,
                          std::string("cannot be opened for writing: ") + std::strerror(errno));
  }
  /// The same after refuse_overlap(target, {}, read_folders): a target inside a folder the
  /// run reads is refused before anything is opened.
  atomic_output(std::string target, const std::vector<std::string>& read_folders,
                bool stream_partial = false)
      : atomic_output((refuse_overlap(target, {}, read_folders), std::move(target)),
                      stream_partial) {}
  atomic_output(const atomic_output&) = delete;
  atomic_output& operator=(const atomic_output&) = delete;
  ~atomic_output() {
    if (committed_ || in_place_) return;
    out_.close();
    if (!partial_) {
      std::error_code ec;
      std::filesystem::remove(temporary_, ec);
    }
  }

  [[nodiscard]] std::ostream& stream() { return out_; }
  [[nodiscard]] const std::string& target() const noexcept { return target_; }
  /// Where the bytes go until commit(): the target itself for a non-regular target.
  [[nodiscard]] const std::string& temporary() const noexcept { return temporary_; }

  /// Pushes what was written to the file; throws naming the file if any write failed.
  void flush() {
    out_.flush();
    if (!out_) detail::output_fail(in_place_ ? target_ : temporary_, "write failed");
  }

  /// Flushes, closes (checked) and renames the temporary file over the target.
  void commit() {
    flush();
    out_.close();
    if (out_.fail()) detail::output_fail(in_place_ ? target_ : temporary_, "close failed");
    if (!in_place_) {
      std::error_code ec;
      std::filesystem::rename(temporary_, target_, ec);
      if (ec) {
        std::filesystem::remove(temporary_, ec);
        detail::output_fail(target_, "cannot replace it with the finished output: " + ec.message());
      }
    }
    committed_ = true;
  }

 private:
  std::string target_, temporary_;
  bool partial_ = false, in_place_ = false, committed_ = false;
  std::ofstream out_;
};

}  // namespace articulate::io
