// Outputs written whole or not at all (examples/common/atomic_output.hpp): the target
// appears only on commit, an unfinished output leaves the previous file, write errors are
// reported naming the file, and an output may not replace an input.
#include "common/atomic_output.hpp"
#include "common/sequence_io.hpp"

#include "test_support.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class F>
std::string error_of(const F& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("atomic_output: the target appears whole on commit, replacing the previous file") {
  const fs::path dir = fresh_dir("commit");
  const fs::path target = dir / "out.csv";
  std::ofstream(target) << "previous\n";
  {
    io::atomic_output out(target.string());
    out.stream() << "new content\n";
    out.flush();
    CHECK(slurp(target) == "previous\n");  // not yet visible
    CHECK(fs::exists(out.temporary()));
    CHECK(fs::path(out.temporary()).parent_path() == dir);  // same folder: rename is atomic
    out.commit();
  }
  CHECK(slurp(target) == "new content\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("atomic_output: an output never committed leaves the previous file and no temporary") {
  const fs::path dir = fresh_dir("abandon");
  const fs::path target = dir / "out.csv";
  std::ofstream(target) << "previous\n";
  const std::string message = error_of([&] {
    io::atomic_output out(target.string());
    out.stream() << "half a row,";
    throw std::runtime_error("the run failed half-way");
  });
  CHECK(message == "the run failed half-way");
  CHECK(slurp(target) == "previous\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("atomic_output: a streaming output keeps OUT.partial when interrupted") {
  const fs::path dir = fresh_dir("partial");
  const fs::path target = dir / "out.csv";
  {
    io::atomic_output out(target.string(), true);
    CHECK(out.temporary() == target.string() + ".partial");
    out.stream() << "frame 0\n";
    out.flush();
  }  // interrupted: no commit
  CHECK_FALSE(fs::exists(target));
  CHECK(slurp(target.string() + ".partial") == "frame 0\n");
  {
    io::atomic_output out(target.string(), true);
    out.stream() << "frame 0\nframe 1\n";
    out.commit();
  }
  CHECK(slurp(target) == "frame 0\nframe 1\n");
  CHECK_FALSE(fs::exists(target.string() + ".partial"));
}

TEST_CASE("atomic_output: /dev/full is written in place and the failed write is reported") {
  const std::string message = error_of([] {
    io::atomic_output out("/dev/full");
    out.stream() << std::string(1 << 16, 'x');
    out.commit();
  });
  INFO("message: ", message);
  CHECK(message.find("'/dev/full'") != std::string::npos);
  CHECK(message.find("failed") != std::string::npos);
  // Through a writer of the examples too.
  const std::string csv = error_of([] { io::write_joints_csv("/dev/full", {io::joint_row{}}); });
  CHECK(csv.find("'/dev/full'") != std::string::npos);
}

TEST_CASE("atomic_output: a folder that cannot be written is reported and nothing changes") {
  const fs::path dir = fresh_dir("read_only");
  const fs::path target = dir / "out.csv";
  std::ofstream(target) << "previous\n";
  ::chmod(dir.c_str(), 0555);
  // Permissions do not bind the superuser: then use a folder no one may create files in.
  const bool bound = ::access(dir.c_str(), W_OK) != 0;
  const std::string where = bound ? target.string() : "/proc/articulate_out.csv";
  const std::string message = error_of([&] { io::write_joints_csv(where, {io::joint_row{}}); });
  INFO("message: ", message);
  CHECK(message.find("cannot be opened for writing") != std::string::npos);
  ::chmod(dir.c_str(), 0755);
  CHECK(slurp(target) == "previous\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("refuse_overlap: an output equal to an input file or inside an input folder") {
  const fs::path dir = fresh_dir("overlap");
  fs::create_directories(dir / "seq" / "depth");
  std::ofstream(dir / "seq" / "joints.csv") << "frame,joint,u,v,z\n";
  const std::string seq = (dir / "seq").string();
  const std::string truth = (dir / "seq" / "joints.csv").string();
  CHECK(error_of([&] { io::refuse_overlap(truth, {}, {seq}); }).find("inside the input folder") !=
        std::string::npos);
  CHECK(error_of([&] {
          io::refuse_overlap(seq + "/depth/000000.pgm", {}, {seq});
        }).find("inside the input folder") != std::string::npos);
  CHECK(error_of([&] {
          io::refuse_overlap(seq + "/../seq/./camera.txt", {}, {seq});
        }).find("inside the input folder") != std::string::npos);
  CHECK(error_of([&] { io::refuse_overlap(seq, {}, {seq}); }).find("input folder") !=
        std::string::npos);
  CHECK(error_of([&] { io::refuse_overlap(truth, {truth}); }).find("a file this run reads") !=
        std::string::npos);
  // Beside the folder, or a folder whose name merely starts the same, is fine.
  CHECK(error_of([&] { io::refuse_overlap((dir / "out.csv").string(), {truth}, {seq}); }).empty());
  CHECK(error_of([&] {
          io::refuse_overlap((dir / "seq2" / "out.csv").string(), {}, {seq});
        }).empty());
  CHECK(error_of([&] { io::refuse_overlap((dir / "out.csv").string(), {""}, {""}); }).empty());
}
