#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "store/atomic_file.h"
#include "store/dataset_io.h"
#include "store/npy.h"
#include "support/temp_dir.h"

using namespace qscope;
using qscope::test::TempDir;

TEST_CASE("npy round trip keeps dtype, shape and bytes", "[store][npy]") {
  TempDir dir;
  const std::vector<double> v = {1.5, -2.25, 3e-300, 0.0, 7, 8};
  WriteNpy(dir.File("a.npy"), MakeNpy(v, {2, 3}));
  std::vector<int64_t> shape;
  const auto back = ReadNpyChecked<double>(dir.File("a.npy"), {-1, 3}, &shape);
  CHECK(back == v);
  CHECK(shape == std::vector<int64_t>{2, 3});
  // numpy's header: magic, version 1.0, total header size a multiple of 64
  const std::string bytes = ReadFile(dir.File("a.npy"));
  CHECK(bytes.substr(0, 6) == "\x93NUMPY");
  CHECK((bytes.size() - v.size() * 8) % 64 == 0);
  CHECK(bytes.find("'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }") !=
        std::string::npos);
  WriteNpy(dir.File("b.npy"), MakeNpy(std::vector<uint8_t>{1, 0, 1}, {3}));
  CHECK(ReadFile(dir.File("b.npy")).find("'shape': (3,)") != std::string::npos);
}

TEST_CASE("npy reader rejects truncated, foreign and mistyped files by name", "[store][npy]") {
  TempDir dir;
  WriteNpy(dir.File("a.npy"), MakeNpy(std::vector<float>{1, 2, 3, 4}, {4}));
  std::string bytes = ReadFile(dir.File("a.npy"));
  WriteFileAtomic(dir.File("short.npy"), bytes.substr(0, bytes.size() - 3));
  CHECK_THROWS_WITH(ReadNpy(dir.File("short.npy")),
                    Catch::Contains("short.npy") && Catch::Contains("truncated"));
  WriteFileAtomic(dir.File("foreign.npy"), "hello, world");
  CHECK_THROWS_WITH(ReadNpy(dir.File("foreign.npy")),
                    Catch::Contains("foreign.npy") && Catch::Contains("magic"));
  CHECK_THROWS_WITH(ReadNpyChecked<double>(dir.File("a.npy"), {4}), Catch::Contains("dtype <f4"));
  CHECK_THROWS_WITH(ReadNpyChecked<float>(dir.File("a.npy"), {2, 2}),
                    Catch::Contains("shape (4,)"));
  CHECK_THROWS_WITH(ReadNpy(dir.File("missing.npy")), Catch::Contains("missing.npy"));
  WriteFileAtomic(dir.File("empty.npy"), "");
  CHECK_THROWS_AS(ReadNpy(dir.File("empty.npy")), StoreError);
}

TEST_CASE("atomic writes leave no temporary files and replace whole files", "[store]") {
  TempDir dir;
  WriteFileAtomic(dir.File("f.txt"), "first");
  WriteFileAtomic(dir.File("f.txt"), "second");
  CHECK(ReadFile(dir.File("f.txt")) == "second");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  CHECK(files == 1);
  CHECK_THROWS_WITH(WriteFileAtomic(dir.File("no/such/dir/f.txt"), "x"),
                    Catch::Contains("no/such/dir/f.txt"));
  CHECK_THROWS_AS(CheckWritable(dir.File("nodir/x.csv")), StoreError);
  CHECK_NOTHROW(CheckWritable(dir.File("x.csv")));
}

TEST_CASE("data set directories round-trip and are validated", "[store][dataset]") {
  TempDir dir;
  const TransitionDataset d = CollectRandomDataset(1234, 5);
  SaveDataset(dir.path(), d);
  const TransitionDataset back = LoadDataset(dir.path());
  REQUIRE(back.size() == d.size());
  CHECK(back.action == d.action);
  CHECK(back.reward == d.reward);
  CHECK(back.seed == 5);
  CHECK(std::memcmp(back.next_state.data(), d.next_state.data(),
                    d.size() * sizeof(CartPoleState)) == 0);
  // a truncated column is named
  const std::string bytes = ReadFile(dir.File("rewards.npy"));
  WriteFileAtomic(dir.File("rewards.npy"), bytes.substr(0, bytes.size() / 2));
  CHECK_THROWS_WITH(LoadDataset(dir.path()), Catch::Contains("rewards.npy"));
  // a foreign metadata file is named
  WriteFileAtomic(dir.File("dataset.json"), "{\"kind\": \"something-else\"}");
  CHECK_THROWS_WITH(LoadDataset(dir.path()),
                    Catch::Contains("dataset.json") && Catch::Contains("not a qscope data set"));
  WriteFileAtomic(dir.File("dataset.json"), "{not json");
  CHECK_THROWS_WITH(LoadDataset(dir.path()), Catch::Contains("not valid JSON"));
}
