// .rstrat writer/loader: round trip, determinism, and refusal of damaged or hostile files.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "rsc/executive.hpp"
#include "rsc/strategy_table.hpp"
#include "rstrat_bytes.hpp"
#include "sample_game.hpp"

namespace rsc::rt {
namespace {

const StrategyTable& sample() {
  static const StrategyTable t = sample::make_table();
  return t;
}

using test::crc32_ref;

TEST(TableIo, Crc32IsZlibs) {
  EXPECT_EQ(crc32_ref("123456789"), 0xCBF43926u);  // the standard check value
  EXPECT_EQ(crc32_ref(""), 0u);
}

void put32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t get32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return v;
}
// Rewrites the header's length and checksum so that structural checks are reached.
void fix_header(std::string& s) {
  const std::uint64_t len = s.size() - 24;
  for (int i = 0; i < 8; ++i) s[16 + i] = static_cast<char>((len >> (8 * i)) & 0xFF);
  put32(s, 12, crc32_ref(std::string_view(s).substr(24)));
}

// A loaded table must be usable: valid, and the executive answers without failing.
void exercise(const LoadResult& r) {
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(validate_table(r.table).first, LoadError::Ok);
  Executive ex(r.table);
  Decision d = ex.next();
  (void)d;
}

TEST(TableIo, SampleIsValidAndWinning) {
  auto [e, m] = validate_table(sample());
  EXPECT_EQ(e, LoadError::Ok) << m;
  EXPECT_TRUE(sample().winning);
  EXPECT_GT(sample().rows.size(), 20u);
  EXPECT_GT(sample().paths.size(), 3u);
}

TEST(TableIo, RoundTripIsExactAndDeterministic) {
  const std::string bytes = write_table(sample());
  LoadResult r = load_table(bytes);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.table == sample());
  EXPECT_EQ(write_table(r.table), bytes);
  EXPECT_EQ(write_table(sample::make_table()), bytes);  // a fresh, equal table: same bytes
  // header as documented in docs/rstrat.md
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89RSTRAT\n"));
  EXPECT_EQ(get32(bytes, 8), kFormatVersion);
  EXPECT_EQ(get32(bytes, 12), crc32_ref(std::string_view(bytes).substr(24)));
  EXPECT_EQ(bytes.substr(24, 4), "META");
}

TEST(TableIo, RoundTripKeepsInfinityAndEmptyParts) {
  StrategyTable t = sample();
  t.value = std::numeric_limits<double>::infinity();
  t.winning = false;
  t.parameters.clear();
  t.rows.back().value = std::numeric_limits<double>::infinity();
  t.rows.back().paths.clear();
  LoadResult r = load_table(write_table(t));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.table == t);
}

TEST(TableIo, FileRoundTrip) {
  const std::string path = ::testing::TempDir() + "rsc_sample.rstrat";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string b = write_table(sample());
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
  LoadResult r = load_table_file(path);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.table == sample());
  LoadResult missing = load_table_file(path + ".missing");
  EXPECT_EQ(missing.error, LoadError::Io);
  EXPECT_NE(missing.message.find(".missing"), std::string::npos);
}

TEST(TableIo, HeaderErrorsHaveTheirCodes) {
  const std::string good = write_table(sample());
  EXPECT_EQ(load_table("").error, LoadError::TooShort);
  std::string s = good;
  s[1] = 'X';
  EXPECT_EQ(load_table(s).error, LoadError::BadMagic);
  s = good;
  put32(s, 8, kFormatVersion + 1);
  EXPECT_EQ(load_table(s).error, LoadError::UnsupportedVersion);
  s = good + "x";
  EXPECT_EQ(load_table(s).error, LoadError::BadLength);
  s = good;
  s[s.size() - 1] ^= 0x10;
  LoadResult r = load_table(s);
  EXPECT_EQ(r.error, LoadError::BadChecksum);
  EXPECT_FALSE(r.message.empty());
}

TEST(TableIo, EveryPrefixIsRefused) {
  const std::string good = write_table(sample());
  for (std::size_t n = 0; n < good.size(); ++n) {
    LoadResult r = load_table(std::string_view(good).substr(0, n));
    ASSERT_FALSE(r.ok()) << "prefix " << n;
    EXPECT_FALSE(r.message.empty());
    // with the header fixed, the parser itself must see the truncation
    if (n >= 24) {
      std::string p = good.substr(0, n);
      fix_header(p);
      LoadResult r2 = load_table(p);
      ASSERT_FALSE(r2.ok()) << "fixed prefix " << n;
      EXPECT_NE(r2.error, LoadError::BadChecksum);
    }
  }
}

TEST(TableIo, EveryByteFlippedIsRefusedOrHarmless) {
  const std::string good = write_table(sample());
  std::size_t refused_fixed = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (unsigned char mask : {0x01, 0xFF}) {
      std::string s = good;
      s[i] = static_cast<char>(s[i] ^ mask);
      ASSERT_FALSE(load_table(s).ok()) << "byte " << i;  // the checksum (or header) catches it
      if (i >= 24) {
        fix_header(s);
        LoadResult r = load_table(s);
        if (r.ok()) exercise(r);
        else ++refused_fixed;
      }
    }
  }
  // most structural bytes matter: a large share of re-checksummed flips must still be refused
  EXPECT_GT(refused_fixed, good.size() / 4);
}

TEST(TableIo, RandomMultiByteMutationsNeverCrash) {
  const std::string good = write_table(sample());
  std::mt19937_64 rng(12345);
  std::size_t loaded = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    std::string s = good;
    const int nmut = 1 + static_cast<int>(rng() % 8);
    for (int m = 0; m < nmut; ++m) {
      const std::size_t at = 24 + rng() % (s.size() - 24);
      switch (rng() % 4) {
        case 0: s[at] = static_cast<char>(rng()); break;
        case 1: s.erase(at, 1 + rng() % 8); break;
        case 2: s.insert(at, std::string(1 + rng() % 8, static_cast<char>(rng()))); break;
        case 3:  // a hostile count
          if (at + 4 <= s.size()) put32(s, at, static_cast<std::uint32_t>(rng() % 2 ? 0xFFFFFFFFu : rng()));
          break;
      }
    }
    if (s.size() < 24) continue;
    fix_header(s);
    LoadResult r = load_table(s);
    if (r.ok()) {
      ++loaded;
      exercise(r);
    } else {
      EXPECT_FALSE(r.message.empty());
    }
  }
  EXPECT_LT(loaded, 4000u);
}

TEST(TableIo, HostileObjectCountIsRefusedWithoutAllocating) {
  std::string s = write_table(sample());
  // NAME section starts after META; its first u32 is the object count
  const std::size_t meta_len = get32(s, 28);  // low half of META's u64 length
  const std::size_t name_at = 24 + 12 + meta_len;
  ASSERT_EQ(s.substr(name_at, 4), "NAME");
  put32(s, name_at + 12, 0xFFFFFFFFu);
  fix_header(s);
  LoadResult r = load_table(s);
  EXPECT_EQ(r.error, LoadError::BadCount) << r.message;
  put32(s, name_at + 12, 4000);  // under the limit but cannot fit
  fix_header(s);
  r = load_table(s);
  EXPECT_EQ(r.error, LoadError::Truncated) << r.message;
}

TEST(TableIo, ValidatorNamesTheProblem) {
  auto expect = [](StrategyTable t, LoadError e, bool representable = true) {
    auto [got, msg] = validate_table(t);
    EXPECT_EQ(got, e) << msg;
    EXPECT_FALSE(msg.empty());
    // the loader applies the same checks to the written bytes (when the format can carry
    // the defect at all: the writer writes exactly dof values per configuration)
    if (representable) {
      EXPECT_EQ(load_table(write_table(t)).error, e);
    }
  };
  StrategyTable t = sample();
  std::swap(t.rows[0], t.rows[1]);
  expect(t, LoadError::BadRow);
  t = sample();
  t.rows.push_back(t.rows.back());
  expect(t, LoadError::BadRow);
  t = sample();
  t.rows[0].paths.push_back(static_cast<std::uint32_t>(t.paths.size()));
  expect(t, LoadError::BadIndex);
  t = sample();
  t.rows[0].cost = std::numeric_limits<double>::infinity();
  expect(t, LoadError::BadValue);
  t = sample();
  t.rows[0].h = t.human_moves + 1;
  expect(t, LoadError::BadIndex);
  t = sample();
  t.dfa.edges[0].cubes = {{0, 0}};  // q0 edges overlap
  expect(t, LoadError::BadDfa);
  t = sample();
  t.dfa.edges[1].cubes = {{3, 2}};  // q0 misses the letter p0&p1
  expect(t, LoadError::BadDfa);
  t = sample();
  t.states.push_back(t.states[0]);
  expect(t, LoadError::BadState);
  t = sample();
  t.states[0].loc = {0, 0};  // two objects at l0
  expect(t, LoadError::BadState);
  t = sample();
  t.propositions[0].objects = {5};
  expect(t, LoadError::BadIndex);
  t = sample();
  t.winning = !t.winning;
  expect(t, LoadError::BadValue);
  t = sample();
  t.grasp_configs[0].q.push_back(0);
  expect(t, LoadError::BadCount, false);
  t = sample();
  for (auto& r : t.rows)  // an action that is not enabled in its state
    if (r.action.kind == ActionKind::Grab) {
      r.action.kind = ActionKind::Drop;
      break;
    }
  expect(t, LoadError::BadRow);
  // robot blocks (section BLCK)
  const RobotBlock home_block{RobotBlock::Place::Home, 0, 0, 0, 1, 0b01};
  const RobotBlock at_block{RobotBlock::Place::PreGrasp, 0, 0, 0, 1, 0b10};
  t = sample();
  t.robot_blocks = {home_block, at_block};
  EXPECT_EQ(validate_table(t).first, LoadError::Ok) << validate_table(t).second;
  EXPECT_EQ(load_table(write_table(t)).table, t);
  t.robot_blocks = {at_block, home_block};  // not sorted
  expect(t, LoadError::BadValue);
  t.robot_blocks = {home_block, home_block};  // duplicated
  expect(t, LoadError::BadValue);
  t.robot_blocks = {RobotBlock{RobotBlock::Place::Home, 0, 0, 0, 1, 0}};  // no object
  expect(t, LoadError::BadValue);
  t.robot_blocks = {RobotBlock{RobotBlock::Place::Home, 0, 0, 0, 1, 0b100}};  // object 2 of 2
  expect(t, LoadError::BadValue);
  t.robot_blocks = {RobotBlock{RobotBlock::Place::PreGrasp, 0, 0, 0, 9, 1}};  // no location 9
  expect(t, LoadError::BadIndex);
  t.robot_blocks = {RobotBlock{RobotBlock::Place::PrePlace, 0, 0, 7, 1, 1}};  // no object 7 to hold
  expect(t, LoadError::BadIndex);
  t.robot_blocks = {RobotBlock{static_cast<RobotBlock::Place>(3), 0, 0, 0, 1, 1}};
  expect(t, LoadError::BadValue);
}

TEST(TableIo, DescribeShowsTheHeader) {
  const std::string d = describe_table(sample());
  for (const char* s : {"format: rstrat 5", "scene: sample", "algorithm: recursive", "human moves k: 2",
                        "param milestones: 2000", "winning: yes", "objects: 2", "rows: "})
    EXPECT_NE(d.find(s), std::string::npos) << s << "\n" << d;
  EXPECT_NE(d.find("value E_p: "), std::string::npos);
}

}  // namespace
}  // namespace rsc::rt
