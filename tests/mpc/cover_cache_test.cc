// Copyright 2026 The spherecover Authors.
// CoverCache::Store and Load: covers that persist between runs, re-validated
// when read back, and never written over without being asked to.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/cover/cover_io.h"
#include "spherecover/mpc/robust_cover_mpc.h"

namespace spherecover::mpc {
namespace {

namespace fs = std::filesystem;
using Kind = RobustCoverMpcOptions::CoverKind;

// A fresh directory under the test's temporary directory.
fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("spherecover_cover_cache_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void Spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
}

// Three kinds of cover, of which the refined one (2-D, R/eps = 1.5: 5
// centres, about half a second) is the one worth keeping.
std::shared_ptr<CoverCache> Filled() {
  auto cache = std::make_shared<CoverCache>();
  cache->Get(2, 1.5, Kind::kBest, "best", 1);
  cache->Get(2, 2.5, Kind::kCentered, "best", 1);
  cache->Get(3, 2.0, Kind::kOptimized, "best", 1);
  return cache;
}

// The key of the three in Filled, with where Store puts each: in key order,
// "2/1.5/best/...", "2/2.5/centered/...", "3/2/optimized/...".
struct Stored {
  fs::path dir;
  std::shared_ptr<CoverCache> cache;
};

Stored StoreFilled(const std::string& name) {
  Stored s{FreshDir(name), Filled()};
  EXPECT_EQ(s.cache->Store(s.dir.string()), 3u);
  return s;
}

// Expects Load to throw a DataFileError naming file and field.
void ExpectRefused(const fs::path& dir, const fs::path& file, const std::string& field) {
  CoverCache loaded;
  try {
    loaded.Load(dir.string());
    ADD_FAILURE() << "Load accepted a bad " << file << " (field " << field << ")";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
  EXPECT_EQ(loaded.size(), 0u) << "all or nothing";
}

TEST(CoverCacheStore, RoundTripServesTheSameCoversWithoutComputing) {
  const Stored s = StoreFilled("round_trip");
  EXPECT_EQ(s.cache->computed(), 3u);
  for (const char* f : {"cover_cache.json", "cover-000.json", "cover-001.json", "cover-002.json"})
    EXPECT_TRUE(fs::exists(s.dir / f)) << f;
  CoverCache loaded;
  EXPECT_EQ(loaded.Load(s.dir.string()), 3u);
  EXPECT_EQ(loaded.size(), 3u);
  struct Key {
    int dim;
    double ratio;
    Kind kind;
  };
  for (const Key& k :
       {Key{2, 1.5, Kind::kBest}, Key{2, 2.5, Kind::kCentered}, Key{3, 2.0, Kind::kOptimized}}) {
    bool computed = true;
    const auto a = s.cache->Get(k.dim, k.ratio, k.kind, "best", 1);
    const auto b = loaded.Get(k.dim, k.ratio, k.kind, "best", 1, &computed);
    EXPECT_FALSE(computed) << k.dim << " " << k.ratio;
    EXPECT_EQ(a->cover.centers, b->cover.centers);  // bit for bit (round-trip precision)
    EXPECT_EQ(a->cover.method, b->cover.method);
    EXPECT_EQ(a->cover.certificate.max_gap, b->cover.certificate.max_gap);
    EXPECT_EQ(a->lattice, b->lattice);
    EXPECT_EQ(a->cover.frame.valid(), b->cover.frame.valid());
    if (a->cover.frame.valid()) {
      EXPECT_EQ(a->cover.frame.scale, b->cover.frame.scale);
      EXPECT_EQ(a->cover.frame.offset, b->cover.frame.offset);
      // The decoder is rebuilt from the stored frame.
      EXPECT_TRUE(NearestCenterIndex(b->cover, b->lattice).uses_decoder());
    }
    EXPECT_EQ(a->seconds, b->seconds);
  }
  EXPECT_EQ(s.cache->Get(2, 1.5, Kind::kBest, "best", 1)->cover.method, "refined");
  EXPECT_EQ(loaded.computed(), 0u);
  // A key Get rounds to the stored one is served too.
  loaded.Get(2, 1.5 - 1e-14, Kind::kBest, "best", 1);
  EXPECT_EQ(loaded.computed(), 0u);
  // Loading again adds nothing: the held covers are kept.
  EXPECT_EQ(loaded.Load(s.dir.string()), 0u);
  fs::remove_all(s.dir);
}

TEST(CoverCacheStore, OnlyTheStoredKeysAreServed) {
  // (tests/python/test_cover_cache.py runs a controller on a loaded cache.)
  const Stored s = StoreFilled("keys");
  auto loaded = std::make_shared<CoverCache>();
  loaded->Load(s.dir.string());
  bool computed = true;
  loaded->Get(2, 1.5, Kind::kBest, "best", 1, &computed);
  EXPECT_FALSE(computed);
  // A different seed, kind or lattice is another key: computed, not
  // served by a stored cover of another key.
  loaded->Get(2, 2.5, Kind::kCentered, "A2", 1, &computed);
  EXPECT_TRUE(computed);
  EXPECT_EQ(loaded->computed(), 1u);
  fs::remove_all(s.dir);
}

TEST(CoverCacheStore, EveryStoredCoverIsACoverFileThatVerifyAccepts) {
  const Stored s = StoreFilled("verify");
  for (const char* f : {"cover-000.json", "cover-001.json", "cover-002.json"}) {
    const BallCover c = ReadCoverFile((s.dir / f).string());
    EXPECT_TRUE(c.certificate.covered) << f;
  }
  const std::string binary = SPHERECOVER_BINARY;
  if (!binary.empty()) {
    for (const char* f : {"cover-000.json", "cover-001.json", "cover-002.json"}) {
      const std::string command =
          "'" + binary + "' verify '" + (s.dir / f).string() + "' > /dev/null 2>&1";
      EXPECT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  fs::remove_all(s.dir);
}

TEST(CoverCacheStore, RefusesToOverwriteWithoutTheFlag) {
  const Stored s = StoreFilled("overwrite");
  const std::string before = Slurp(s.dir / "cover_cache.json");
  // Another cache, other covers: refused before anything is written.
  CoverCache other;
  other.Get(2, 3.0, Kind::kCentered, "best", 1);
  try {
    other.Store(s.dir.string());
    ADD_FAILURE() << "Store wrote over an existing cache";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.file(), (s.dir / "cover_cache.json").string());
    EXPECT_NE(std::string(e.what()).find("overwrite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(s.dir / "cover_cache.json"), before);
  // Only a cover file in the way is refused too, by its name.
  const fs::path lone = FreshDir("overwrite_lone");
  fs::create_directories(lone);
  Spit(lone / "cover-000.json", "{}");
  try {
    other.Store(lone.string());
    ADD_FAILURE() << "Store wrote over a cover file";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.file(), (lone / "cover-000.json").string());
  }
  EXPECT_FALSE(fs::exists(lone / "cover_cache.json"));
  EXPECT_EQ(Slurp(lone / "cover-000.json"), "{}");
  // With the flag it replaces them.
  EXPECT_EQ(other.Store(s.dir.string(), /*overwrite=*/true), 1u);
  CoverCache loaded;
  EXPECT_EQ(loaded.Load(s.dir.string()), 1u);
  fs::remove_all(s.dir);
  fs::remove_all(lone);
}

TEST(CoverCacheStore, ABrokenFileIsRefusedByNameAndField) {
  const Stored s = StoreFilled("broken");
  const fs::path index = s.dir / "cover_cache.json";
  const fs::path refined = s.dir / "cover-000.json";   // 2-D, 1.5, best (refined)
  const fs::path centered = s.dir / "cover-001.json";  // 2-D, 2.5, centered
  const std::string index_text = Slurp(index);
  const std::string refined_text = Slurp(refined);
  const std::string centered_text = Slurp(centered);
  auto restore = [&] {
    Spit(index, index_text);
    Spit(refined, refined_text);
    Spit(centered, centered_text);
  };
  auto edit = [](const fs::path& p, const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = nlohmann::json::parse(Slurp(p));
    change(j);
    Spit(p, j.dump(2));
  };

  // Not JSON.
  Spit(refined, refined_text.substr(0, refined_text.size() / 2));
  ExpectRefused(s.dir, refined, "");
  restore();
  // The cover file's own checks (cover_io.h).
  edit(refined, [](nlohmann::json& j) { j["eps"] = -1; });
  ExpectRefused(s.dir, refined, "eps");
  restore();
  // A valid cover file that does not fit its key.
  edit(refined, [](nlohmann::json& j) { j["eps"] = 0.5; });
  ExpectRefused(s.dir, refined, "eps");
  restore();
  edit(refined, [](nlohmann::json& j) { j["radius"] = 1.25; });
  ExpectRefused(s.dir, refined, "radius");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][0]["dim"] = 3; });
  ExpectRefused(s.dir, refined, "dim");
  restore();
  // The centred key's file swapped for the refined cover: a key of another
  // ratio, and of another kind once the ratio fits.
  Spit(centered, refined_text);
  ExpectRefused(s.dir, centered, "radius");
  edit(centered, [](nlohmann::json& j) {
    j["radius"] = 2.5;
    j["method"] = "lattice:A2*:optimized";
  });
  ExpectRefused(s.dir, centered, "method");
  restore();
  // A centre moved: the recorded certificate still says covered, the
  // exact check finds the gap.
  edit(refined, [](nlohmann::json& j) {
    j["centers"][0][0] = 40.0;
    j["centers"][0][1] = 40.0;
  });
  ExpectRefused(s.dir, refined, "centers");
  restore();
  edit(refined, [](nlohmann::json& j) { j["certificate"]["covered"] = false; });
  ExpectRefused(s.dir, refined, "certificate");
  restore();
  // The index: its format, a ratio Get would never use, a frame that is
  // not the lattice's, a path out of the directory.
  edit(index, [](nlohmann::json& j) { j["format"] = "spherecover-cover-cache/9"; });
  ExpectRefused(s.dir, index, "format");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][1]["ratio"] = 2.5000000000001; });
  ExpectRefused(s.dir, index, "covers[1].ratio");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][1]["frame"]["scale"] = 1.0; });
  ExpectRefused(s.dir, index, "covers[1].frame.scale");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][1]["frame"]["offset"][0] = 0.25; });
  ExpectRefused(s.dir, centered, "centers[0]");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][1].erase("frame"); });
  ExpectRefused(s.dir, index, "covers[1].frame");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][1]["file"] = "../cover-001.json"; });
  ExpectRefused(s.dir, index, "covers[1].file");
  restore();
  edit(index, [](nlohmann::json& j) { j["covers"][2]["cover"] = "fewest"; });
  ExpectRefused(s.dir, index, "covers[2].cover");
  restore();
  // A missing file is named too.
  fs::remove(centered);
  ExpectRefused(s.dir, centered, "");
  restore();
  CoverCache fine;
  EXPECT_EQ(fine.Load(s.dir.string()), 3u);
  fs::remove_all(s.dir);
  // No index at all.
  ExpectRefused(s.dir, index, "");
}

}  // namespace
}  // namespace spherecover::mpc
