// The point files of InterestData.h: the .vwip, .match and .key layouts byte by byte (expected
// bytes built by hand from the module notes' offsets), round trips, and every kind of bad file.
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/detail/PointFiles.h>

#include <vw/Core/Exception.h>

#include "../../FileIO/tests/ScratchDirTest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

using namespace vw;
using namespace vw::ip;
using ::testing::HasSubstr;

namespace {

using Bytes = std::vector<unsigned char>;

void put_le(Bytes& b, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
void u8(Bytes& b, uint8_t v) { b.push_back(v); }
void u32(Bytes& b, uint32_t v) { put_le(b, v, 4); }
void u64(Bytes& b, uint64_t v) { put_le(b, v, 8); }
void f32(Bytes& b, float v) { put_le(b, std::bit_cast<uint32_t>(v), 4); }

/// A record by the notes: 0 x, 4 y, 8 ix, 12 iy, 16 orientation, 20 scale, 24 interest,
/// 28 polarity, 29 octave, 33 scale_lvl, 37 n, 45 descriptor.
Bytes record(float x, float y, int32_t ix, int32_t iy, float ori, float scale, float interest, uint8_t pol,
             uint32_t octave, uint32_t lvl, std::vector<float> const& desc) {
  Bytes b;
  f32(b, x), f32(b, y), u32(b, uint32_t(ix)), u32(b, uint32_t(iy)), f32(b, ori), f32(b, scale), f32(b, interest);
  u8(b, pol), u32(b, octave), u32(b, lvl), u64(b, desc.size());
  for (float v : desc) f32(b, v);
  return b;
}

InterestPoint point(float x, float y, float scale, float interest, float ori, bool pol, uint32_t octave,
                    uint32_t lvl, std::vector<float> const& desc) {
  InterestPoint p(x, y, scale, interest, ori, pol, octave, lvl);
  p.descriptor = Vector<float>(desc.size(), desc.data());
  return p;
}

Bytes read_bytes(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}
void write_bytes(std::string const& file, Bytes const& b) {
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<char const*>(b.data()), std::streamsize(b.size()));
}
void append(Bytes& to, Bytes const& from) { to.insert(to.end(), from.begin(), from.end()); }

void expect_same(InterestPoint const& a, InterestPoint const& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.ix, b.ix);
  EXPECT_EQ(a.iy, b.iy);
  EXPECT_EQ(a.orientation, b.orientation);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.interest, b.interest);
  EXPECT_EQ(a.polarity, b.polarity);
  EXPECT_EQ(a.octave, b.octave);
  EXPECT_EQ(a.scale_lvl, b.scale_lvl);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.descriptor[i], b.descriptor[i]);
}

/// The message of the IOErr that f throws (fails the test when it throws nothing else).
template <class F> std::string io_error(F f) {
  try {
    f();
  } catch (IOErr const& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IOErr";
  return "";
}

using InterestFiles = NamedScratchDirTest<"ipfiles">;

std::vector<InterestPoint> two_points() {
  return {point(1.5f, -2.25f, 3.0f, 0.125f, 0.5f, true, 2, 4, {0.25f, -1.0f}),
          point(100.75f, 7.0f, 1.0f, -4.0f, -3.0f, false, 0, 1, {})};
}

} // namespace

TEST_F(InterestFiles, VwipBytesFollowTheNotes) {
  auto const pts = two_points();
  write_binary_ip_file(path("a.vwip"), pts);
  Bytes expect;
  u64(expect, 2);
  append(expect, record(1.5f, -2.25f, 1, -2, 0.5f, 3.0f, 0.125f, 1, 2, 4, {0.25f, -1.0f}));
  append(expect, record(100.75f, 7.0f, 100, 7, -3.0f, 1.0f, -4.0f, 0, 0, 1, {}));
  Bytes const got = read_bytes(path("a.vwip"));
  ASSERT_EQ(got.size(), 8u + 45 + 8 + 45);
  EXPECT_EQ(got, expect);
  // Spot checks of the offsets against literal bytes: 1.5f = 0x3FC00000 at record offset 0,
  // polarity at 28, n = 2 at 37, 0.25f = 0x3E800000 at 45.
  EXPECT_EQ(got[8 + 3], 0x3F);
  EXPECT_EQ(got[8 + 2], 0xC0);
  EXPECT_EQ(got[8 + 28], 1);
  EXPECT_EQ(got[8 + 29], 2);  // octave, little-endian
  EXPECT_EQ(got[8 + 33], 4);  // scale_lvl
  EXPECT_EQ(got[8 + 37], 2);
  EXPECT_EQ(got[8 + 45 + 3], 0x3E);
  EXPECT_EQ(got[8 + 45 + 2], 0x80);
  EXPECT_EQ(entries(), 1);  // no temporary left
}

TEST_F(InterestFiles, VwipRoundTripsVectorsAndLists) {
  auto const pts = two_points();
  write_binary_ip_file(path("v.vwip"), pts);
  auto const back = read_binary_ip_file(path("v.vwip"));
  ASSERT_EQ(back.size(), 2u);
  for (int i = 0; i < 2; ++i) expect_same(back[i], pts[i]);

  InterestPointList const list(pts.begin(), pts.end());
  write_binary_ip_file(path("l.vwip"), list);
  EXPECT_EQ(read_bytes(path("l.vwip")), read_bytes(path("v.vwip")));

  write_binary_ip_file(path("empty.vwip"), std::vector<InterestPoint>());
  EXPECT_EQ(read_bytes(path("empty.vwip")), Bytes(8, 0));
  EXPECT_TRUE(read_binary_ip_file(path("empty.vwip")).empty());
}

TEST_F(InterestFiles, VwipKeepsSpecialValuesBitForBit) {
  float const nan = std::numeric_limits<float>::quiet_NaN();
  auto p = point(-0.0f, 1e30f, std::numeric_limits<float>::infinity(), nan, 1e-40f, false, 0xFFFFFFFFu, 7,
                 std::vector<float>(128, 0.5f));
  write_binary_ip_file(path("s.vwip"), std::vector<InterestPoint>{p});
  auto const back = read_binary_ip_file(path("s.vwip"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(std::bit_cast<uint32_t>(back[0].x), std::bit_cast<uint32_t>(-0.0f));
  EXPECT_TRUE(std::isnan(back[0].interest));
  EXPECT_EQ(back[0].octave, 0xFFFFFFFFu);
  EXPECT_EQ(back[0].size(), 128u);
  EXPECT_EQ(read_bytes(path("s.vwip")).size(), 8u + 45 + 4 * 128);
}

TEST_F(InterestFiles, MatchBytesFollowTheNotes) {
  std::vector<InterestPoint> const a{point(1, 2, 1, 0, 0, false, 0, 0, {1.0f}), point(3, 4, 2, 0, 0, true, 1, 0, {2.0f})};
  std::vector<InterestPoint> const b{point(5, 6, 1, 0, 0, false, 0, 0, {3.0f}), point(7, 8, 1, 0, 0, false, 0, 0, {4.0f})};
  write_binary_match_file(path("m.match"), a, b);
  Bytes expect;
  u64(expect, 2), u64(expect, 2);
  append(expect, record(1, 2, 1, 2, 0, 1, 0, 0, 0, 0, {1.0f}));
  append(expect, record(3, 4, 3, 4, 0, 2, 0, 1, 1, 0, {2.0f}));
  append(expect, record(5, 6, 5, 6, 0, 1, 0, 0, 0, 0, {3.0f}));
  append(expect, record(7, 8, 7, 8, 0, 1, 0, 0, 0, 0, {4.0f}));
  EXPECT_EQ(read_bytes(path("m.match")), expect);

  std::vector<InterestPoint> ra, rb;
  read_binary_match_file(path("m.match"), ra, rb);
  ASSERT_EQ(ra.size(), 2u);
  ASSERT_EQ(rb.size(), 2u);
  for (int i = 0; i < 2; ++i) expect_same(ra[i], a[i]), expect_same(rb[i], b[i]);

  InterestPointList const la(a.begin(), a.end()), lb(b.begin(), b.end());
  write_binary_match_file(path("l.match"), la, lb);
  EXPECT_EQ(read_bytes(path("l.match")), expect);
}

TEST_F(InterestFiles, MatchOfUnequalListsIsRefusedWithoutAFile) {
  std::vector<InterestPoint> const a(2), b(3);
  EXPECT_THROW(write_binary_match_file(path("x.match"), a, b), ArgumentErr);
  EXPECT_EQ(entries(), 0);
}

TEST_F(InterestFiles, KeyTextFollowsTheNotes) {
  std::vector<float> desc(22, 0.0f);
  desc[0] = 0.5f;    // floor(127.5) = 127
  desc[1] = 1.2f;    // clamped to 255
  desc[2] = -0.1f;   // clamped to 0
  desc[3] = std::numeric_limits<float>::quiet_NaN();  // 0
  desc[19] = 0.999f; // 254
  desc[20] = 1.0f / 255.0f + 1e-6f;  // 1
  desc[21] = 1.0f;   // 255
  std::vector<InterestPoint> const pts{point(10.125f, 20.5f, 1.5f, 0, 4.0f, false, 0, 0, desc),
                                       point(0, 1, 2, 0, -0.5f, false, 0, 0, std::vector<float>(22, 0.1f))};
  write_lowe_ascii_ip_file(path("k.key"), pts);
  Bytes const got = read_bytes(path("k.key"));
  std::string const text(got.begin(), got.end());
  std::string const expect =
      "2 22\n"
      "20.50 10.12 1.50 -2.283\n"  // y x scale orientation (4 - 2 pi)
      " 127 255 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 254\n"
      " 1 255\n"
      "1.00 0.00 2.00 -0.500\n"
      " 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25 25\n"
      " 25 25\n";
  EXPECT_EQ(text, expect);
}

TEST_F(InterestFiles, KeyRoundTripGivesTheSameFile) {
  std::vector<InterestPoint> pts;
  for (int i = 0; i < 5; ++i) {
    std::vector<float> desc(128);
    for (int k = 0; k < 128; ++k) desc[k] = float((i * 37 + k * 11) % 256) / 255.0f;
    pts.push_back(point(float(i) * 3.25f, float(i) + 0.5f, 1.0f + float(i), 0, float(i) - 2.0f, false, 0, 0, desc));
  }
  write_lowe_ascii_ip_file(path("a.key"), pts);
  auto const back = read_lowe_ascii_ip_file(path("a.key"));
  ASSERT_EQ(back.size(), 5u);
  EXPECT_FLOAT_EQ(back[2].x, 6.5f);
  EXPECT_FLOAT_EQ(back[2].y, 2.5f);
  EXPECT_FLOAT_EQ(back[2].scale, 3.0f);
  EXPECT_FLOAT_EQ(back[2].orientation, 0.0f);
  EXPECT_NEAR(back[1].descriptor[1], pts[1].descriptor[1], 1.0 / 255);
  write_lowe_ascii_ip_file(path("b.key"), back);
  EXPECT_EQ(read_bytes(path("b.key")), read_bytes(path("a.key")));
  InterestPointList const list(pts.begin(), pts.end());
  write_lowe_ascii_ip_file(path("c.key"), list);
  EXPECT_EQ(read_bytes(path("c.key")), read_bytes(path("a.key")));
}

TEST_F(InterestFiles, KeyRefusesEmptyAndMixedLists) {
  EXPECT_THAT(io_error([&] { write_lowe_ascii_ip_file(path("e.key"), std::vector<InterestPoint>()); }),
              HasSubstr("no interest points"));
  std::vector<InterestPoint> const mixed{point(0, 0, 1, 0, 0, false, 0, 0, {1, 2}),
                                         point(0, 0, 1, 0, 0, false, 0, 0, {1})};
  EXPECT_THROW(write_lowe_ascii_ip_file(path("m.key"), mixed), ArgumentErr);
  EXPECT_EQ(entries(), 0);
}

TEST_F(InterestFiles, WriteIntoAMissingFolderFailsCleanly) {
  std::string const file = path("no/such/dir/a.vwip");
  EXPECT_THAT(io_error([&] { write_binary_ip_file(file, two_points()); }), HasSubstr(file));
  EXPECT_EQ(entries(), 0);
}

TEST_F(InterestFiles, MissingFileNamesItAndTheReason) {
  std::string const file = path("absent.vwip");
  std::string const msg = io_error([&] { read_binary_ip_file(file); });
  EXPECT_THAT(msg, HasSubstr(file));
  EXPECT_THAT(msg, HasSubstr("No such file"));
  std::vector<InterestPoint> a, b;
  EXPECT_THAT(io_error([&] { read_binary_match_file(path("absent.match"), a, b); }), HasSubstr("absent.match"));
  EXPECT_THAT(io_error([&] { read_lowe_ascii_ip_file(path("absent.key")); }), HasSubstr("absent.key"));
  EXPECT_THAT(io_error([&] { read_binary_ip_file(dir.string()); }), HasSubstr("directory"));
}

namespace {
/// A one-point .vwip with a 3-value descriptor.
Bytes good_vwip() {
  Bytes b;
  u64(b, 1);
  append(b, record(1, 2, 1, 2, 0, 1, 0, 0, 0, 0, {1, 2, 3}));
  return b;
}
} // namespace

TEST_F(InterestFiles, BadVwipFilesAreRefusedWithTheReason) {
  struct Case {
    char const* name;
    Bytes bytes;
    char const* reason;
  };
  Bytes huge_count = good_vwip();
  huge_count[7] = 0x10;  // N = 2^60 + 1: no allocation may follow
  Bytes two_claimed = good_vwip();
  two_claimed[0] = 2;
  Bytes huge_desc = good_vwip();
  huge_desc[8 + 37 + 5] = 1;  // n = 2^40 + 3
  Bytes long_desc = good_vwip();
  long_desc[8 + 37] = 4;  // 4 values, 3 present
  Bytes garbage = good_vwip();
  garbage.push_back(0);
  Bytes polarity = good_vwip();
  polarity[8 + 28] = 2;
  Bytes const good = good_vwip();
  std::vector<Case> const cases{
      {"empty", {}, "truncated: it ends inside the point count"},
      {"short_count", Bytes(5, 0), "truncated"},
      {"huge_count", huge_count, "claims 1152921504606846977 points, but the file has room for at most 1"},
      {"two_claimed", two_claimed, "claims 2 points"},
      {"cut_record", Bytes(good.begin(), good.begin() + 30), "room for at most 0"},
      {"cut_descriptor", Bytes(good.begin(), good.end() - 2), "truncated: record 0 claims a descriptor of 3"},
      {"huge_descriptor", huge_desc, "claims a descriptor of 1099511627779 values"},
      {"long_descriptor", long_desc, "truncated: record 0 claims a descriptor of 4 values, 12 bytes left"},
      {"trailing", garbage, "1 bytes of trailing data"},
      {"polarity", polarity, "polarity byte 2"},
  };
  for (auto const& c : cases) {
    SCOPED_TRACE(c.name);
    std::string const file = path(std::string(c.name) + ".vwip");
    write_bytes(file, c.bytes);
    std::string const msg = io_error([&] { read_binary_ip_file(file); });
    EXPECT_THAT(msg, HasSubstr(file));
    EXPECT_THAT(msg, HasSubstr(c.reason));
  }
}

TEST_F(InterestFiles, BadMatchFilesAreRefusedWithTheReason) {
  auto const make = [](uint64_t n1, uint64_t n2, int records) {
    Bytes b;
    u64(b, n1), u64(b, n2);
    for (int i = 0; i < records; ++i) append(b, record(1, 2, 1, 2, 0, 1, 0, 0, 0, 0, {1}));
    return b;
  };
  struct Case {
    char const* name;
    Bytes bytes;
    char const* reason;
  };
  Bytes garbage = make(1, 1, 2);
  garbage.push_back(7);
  Bytes const one = make(1, 1, 2);
  std::vector<Case> const cases{
      {"unequal", make(1, 2, 3), "the point counts of the two images differ (1 and 2)"},
      {"huge", make(uint64_t(1) << 62, uint64_t(1) << 62, 2), "claim 2 x 4611686018427387904 points"},
      {"half", make(2, 2, 3), "claim 2 x 2 points, but the file has room for at most 3"},
      {"cut", Bytes(one.begin(), one.end() - 1), "truncated: record 0 claims a descriptor of 1"},
      {"header", Bytes(12, 0), "truncated: it ends inside the second point count"},
      {"trailing", garbage, "1 bytes of trailing data"},
  };
  for (auto const& c : cases) {
    SCOPED_TRACE(c.name);
    std::string const file = path(std::string(c.name) + ".match");
    write_bytes(file, c.bytes);
    std::vector<InterestPoint> a{InterestPoint()}, b;
    std::string const msg = io_error([&] { read_binary_match_file(file, a, b); });
    EXPECT_THAT(msg, HasSubstr(file));
    EXPECT_THAT(msg, HasSubstr(c.reason));
    EXPECT_EQ(a.size(), 1u);  // the outputs are left alone on error
  }
  write_bytes(path("ok.match"), make(1, 1, 2));
  std::vector<InterestPoint> a, b;
  read_binary_match_file(path("ok.match"), a, b);
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(b.size(), 1u);
}

TEST_F(InterestFiles, BadKeyFilesAreRefusedWithTheReason) {
  struct Case {
    char const* name;
    std::string text;
    char const* reason;
  };
  std::vector<Case> const cases{
      {"empty", "", "truncated: it ends before point count"},
      {"letters", "two 3\n", "\"two\" is not a valid point count"},
      {"huge", "1000000000000 2\n1 2 3 4 5 6\n", "claims 1000000000000 points"},
      {"wide", "1 100000000\n", "claims descriptors of 100000000 values"},
      {"range", "1 2\n1 2 3 4\n 5 256\n", "descriptor value 256, outside 0..255"},
      {"negative", "1 2\n1 2 3 4\n -5 6\n", "descriptor value -5"},
      {"short", "2 2\n1 2 3 4\n 5 6\n1 2 3 4\n 5", "truncated: it ends before descriptor value"},
      {"trailing", "1 2\n1 2 3 4\n 5 6\n 7\n", "trailing data after the last of its 1 points"},
      {"float", "1 2\n1 2 3 4\n 5 6.5\n", "\"6.5\" is not a valid descriptor value"},
  };
  for (auto const& c : cases) {
    SCOPED_TRACE(c.name);
    std::string const file = path(std::string(c.name) + ".key");
    write_bytes(file, Bytes(c.text.begin(), c.text.end()));
    std::string const msg = io_error([&] { read_lowe_ascii_ip_file(file); });
    EXPECT_THAT(msg, HasSubstr(file));
    EXPECT_THAT(msg, HasSubstr(c.reason));
  }
}

TEST(InterestFilesParse, BytesInMemoryNameTheGivenFile) {
  unsigned char const bytes[3] = {1, 2, 3};
  EXPECT_THAT(io_error([&] { vw::ip::detail::parse_binary_ip_file(bytes, 3, "memory.vwip"); }), HasSubstr("memory.vwip"));
}

TEST(InterestFilesVectors, IplistToVectorlistAndBack) {
  std::vector<InterestPoint> const pts{InterestPoint(1.5f, 2.5f, 3), InterestPoint(-4, 5)};
  auto const v = iplist_to_vectorlist(pts);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], Vector3(1.5, 2.5, 1));
  EXPECT_EQ(v[1], Vector3(-4, 5, 1));
  EXPECT_EQ(iplist_to_vectorlist(InterestPointList(pts.begin(), pts.end())), v);

  auto const back = vectorlist_to_iplist({Vector3(2, 4, 2), Vector3(7, 8, 1), Vector3(3, 1, 0)});
  ASSERT_EQ(back.size(), 3u);
  EXPECT_FLOAT_EQ(back[0].x, 1);
  EXPECT_FLOAT_EQ(back[0].y, 2);
  EXPECT_EQ(back[1].ix, 7);
  EXPECT_FLOAT_EQ(back[2].x, 3);  // w = 0 taken as 1
  EXPECT_EQ(back[0].size(), 0u);
  EXPECT_FLOAT_EQ(back[0].scale, 1);
}

TEST_F(InterestFiles, KeyWithExtremeValuesRoundTrips) {
  // Positions a file may hold: NaN, infinities, the largest floats (whose %.2f is 42 characters).
  std::string const text = "2 1\nnan -3e9 3.4e38 -3.4e38\n 0\ninf -inf 1 4\n 255\n";
  write_bytes(path("x.key"), Bytes(text.begin(), text.end()));
  auto const pts = read_lowe_ascii_ip_file(path("x.key"));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].ix, -2147483647 - 1);  // x = -3e9, clamped
  EXPECT_EQ(pts[0].iy, 0);                // y = NaN
  EXPECT_EQ(pts[1].ix, -2147483647 - 1);
  EXPECT_EQ(pts[1].iy, 2147483647);
  write_lowe_ascii_ip_file(path("y.key"), pts);
  auto const again = read_lowe_ascii_ip_file(path("y.key"));
  ASSERT_EQ(again.size(), 2u);
  EXPECT_FLOAT_EQ(again[0].scale, 3.4e38f);
  write_lowe_ascii_ip_file(path("z.key"), again);
  EXPECT_EQ(read_bytes(path("z.key")), read_bytes(path("y.key")));
}

TEST_F(InterestFiles, KeyOrientationNearPiIsStable) {
  // 355 rad wraps to -3.14156 ("-3.142"); 3.1416 is printed as 3.142, and read back and
  // written again it must stay 3.142 (wrapping 3.142 once more would give -3.141). Found by
  // the fuzz target.
  std::vector<InterestPoint> const pts{point(0, 0, 1, 0, 355.0f, false, 0, 0, {}),
                                       point(0, 0, 1, 0, 3.1416f, false, 0, 0, {})};
  write_lowe_ascii_ip_file(path("a.key"), pts);
  Bytes const a = read_bytes(path("a.key"));
  EXPECT_EQ(std::string(a.begin(), a.end()), "2 0\n0.00 0.00 1.00 -3.142\n0.00 0.00 1.00 3.142\n");
  write_lowe_ascii_ip_file(path("b.key"), read_lowe_ascii_ip_file(path("a.key")));
  EXPECT_EQ(read_bytes(path("b.key")), a);
}
