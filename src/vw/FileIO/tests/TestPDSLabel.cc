// The PDS3 label parser: known answers for keywords, nesting, strings, units, lists,
// comments and continuation lines, typed lookups, and the malformed labels it must refuse.
#include <vw/FileIO/PDSLabel.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include <chrono>
#include <string>

using namespace vw;

namespace {

char const* const sample_label =
    "PDS_VERSION_ID = PDS3\r\n"
    "/* File format and length */\r\n"
    "RECORD_TYPE = FIXED_LENGTH\r\n"
    "RECORD_BYTES = 1024\r\n"
    "LABEL_RECORDS = 3\r\n"
    "^IMAGE = 4\r\n"
    "^IMAGE_HEADER = (\"HEADER.DAT\", 600 <BYTES>)\r\n"
    "PRODUCT_ID = 'MGS-M-MOC-NA'\r\n"
    "START_TIME = 1999-03-09T15:36:57.123Z\r\n"
    "NOTE = \"A note that spans\r\n"
    "        two lines\"\r\n"
    "FILTER_NAME = {RED, \"BLUE\", 'GREEN'}\r\n"
    "MATRIX = ((1, 2), (3, 4 <M>))\r\n"
    "LONG_NAME = MARS_GLOBAL_-\r\n"
    "            SURVEYOR\r\n"
    "GROUP = IMAGE_MAP_PROJECTION\r\n"
    "  MAP_SCALE = 0.231 <KM/PIXEL>  /* trailing comment */\r\n"
    "  CENTER_LATITUDE = -12.5\r\n"
    "END_GROUP = IMAGE_MAP_PROJECTION\r\n"
    "OBJECT = IMAGE\r\n"
    "  LINES = 512\r\n"
    "  LINE_SAMPLES = 256\r\n"
    "  SAMPLE_TYPE = MSB_UNSIGNED_INTEGER\r\n"
    "  MISSING_CONSTANT = 16#FF7FFFFB#\r\n"
    "  OBJECT = HISTOGRAM\r\n"
    "    ITEMS = 256\r\n"
    "  END_OBJECT\r\n"
    "END_OBJECT = IMAGE\r\n"
    "END\r\n"
    "binary data after END \x01\x02\xff";

PDSLabel parse(std::string const& text) { return PDSLabel(text, "test.lbl"); }

// The message of the IOErr parsing text throws ("" if none).
std::string parse_error(std::string const& text) {
  try {
    parse(text);
  } catch (IOErr const& e) {
    return e.what();
  }
  return "";
}

TEST(PDSLabel, KeywordsAndTypedLookups) {
  PDSLabel l = parse(sample_label);
  EXPECT_EQ(l.get<std::string>("PDS_VERSION_ID"), "PDS3");
  EXPECT_EQ(l.get<int64>("RECORD_BYTES"), 1024);
  EXPECT_EQ(l.get<int64>("^IMAGE"), 4);
  EXPECT_DOUBLE_EQ(l.get<double>("LABEL_RECORDS"), 3.0);
  EXPECT_EQ(l.get<std::string>("START_TIME"), "1999-03-09T15:36:57.123Z");
  EXPECT_EQ(l.get<std::string>("record_type"), "FIXED_LENGTH"); // case-insensitive
  EXPECT_FALSE(l.has("LINES"));                                  // only inside IMAGE
  EXPECT_EQ(l.get_optional<int64>("NO_SUCH_KEY"), std::nullopt);
}

TEST(PDSLabel, ObjectsAndGroupsNest) {
  PDSLabel l = parse(sample_label);
  EXPECT_EQ(l.get<int64>("IMAGE.LINES"), 512);
  EXPECT_EQ(l.get<int64>("IMAGE.LINE_SAMPLES"), 256);
  EXPECT_EQ(l.get<int64>("IMAGE.HISTOGRAM.ITEMS"), 256);
  EXPECT_DOUBLE_EQ(l.get<double>("IMAGE_MAP_PROJECTION.CENTER_LATITUDE"), -12.5);
  PDSObject const* image = l.find_object("IMAGE");
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->kind, "OBJECT");
  EXPECT_EQ(image->keywords.size(), 4u);
  ASSERT_EQ(image->children.size(), 1u);
  EXPECT_EQ(image->children[0].name, "HISTOGRAM");
  EXPECT_EQ(l.find_object("IMAGE_MAP_PROJECTION")->kind, "GROUP");
  EXPECT_EQ(l.root().children.size(), 2u);
  EXPECT_EQ(l.find("IMAGE.NOPE"), nullptr);
  EXPECT_EQ(l.find_object("NOPE.IMAGE"), nullptr);
}

TEST(PDSLabel, StringsSymbolsUnitsAndContinuation) {
  PDSLabel l = parse(sample_label);
  PDSValue const* note = l.find("NOTE");
  ASSERT_NE(note, nullptr);
  EXPECT_EQ(note->kind, PDSValue::Kind::String);
  EXPECT_EQ(note->text, "A note that spans two lines");
  EXPECT_EQ(l.find("PRODUCT_ID")->kind, PDSValue::Kind::Symbol);
  EXPECT_EQ(l.get<std::string>("PRODUCT_ID"), "MGS-M-MOC-NA");
  PDSValue const* scale = l.find("IMAGE_MAP_PROJECTION.MAP_SCALE");
  EXPECT_EQ(scale->text, "0.231");
  EXPECT_EQ(scale->unit, "KM/PIXEL");
  EXPECT_EQ(l.get<std::string>("LONG_NAME"), "MARS_GLOBAL_SURVEYOR");
  // Radix integers are bit patterns up to 64 bits.
  EXPECT_EQ(l.get<int64>("IMAGE.MISSING_CONSTANT"), int64(0xFF7FFFFB));
}

TEST(PDSLabel, SequencesAndSets) {
  PDSLabel l = parse(sample_label);
  PDSValue const* hdr = l.find("^IMAGE_HEADER");
  ASSERT_NE(hdr, nullptr);
  EXPECT_EQ(hdr->kind, PDSValue::Kind::Sequence);
  ASSERT_EQ(hdr->items.size(), 2u);
  EXPECT_EQ(hdr->items[0].text, "HEADER.DAT");
  EXPECT_EQ(hdr->items[1].text, "600");
  EXPECT_EQ(hdr->items[1].unit, "BYTES");
  PDSValue const* filters = l.find("FILTER_NAME");
  EXPECT_EQ(filters->kind, PDSValue::Kind::Set);
  ASSERT_EQ(filters->items.size(), 3u);
  EXPECT_EQ(filters->items[0].kind, PDSValue::Kind::Word);
  EXPECT_EQ(filters->items[1].kind, PDSValue::Kind::String);
  EXPECT_EQ(filters->items[2].text, "GREEN");
  PDSValue const* m = l.find("MATRIX");
  ASSERT_EQ(m->items.size(), 2u);
  EXPECT_EQ(m->items[1].items[1].text, "4");
  EXPECT_EQ(m->items[1].items[1].unit, "M");
  EXPECT_THROW(l.get<int64>("MATRIX"), IOErr);
  EXPECT_TRUE(parse("A = ()\nEND\n").find("A")->items.empty());
}

TEST(PDSLabel, EndOffsetStopsAtEndLine) {
  std::string const text = sample_label;
  PDSLabel l = parse(text);
  EXPECT_EQ(text.substr(l.end_offset()), "binary data after END \x01\x02\xff");
  // Data may follow END directly.
  EXPECT_EQ(parse("A = 1\nEND\x01\x02").end_offset(), 9u);
  EXPECT_EQ(parse("A = 1\nEND   \r\n  ").end_offset(), 14u);
}

TEST(PDSLabel, Numbers) {
  EXPECT_EQ(parse_pds_integer("42"), 42);
  EXPECT_EQ(parse_pds_integer("-42"), -42);
  EXPECT_EQ(parse_pds_integer("+7"), 7);
  EXPECT_EQ(parse_pds_integer("2#1010#"), 10);
  EXPECT_EQ(parse_pds_integer("-16#FF#"), -255);
  EXPECT_EQ(parse_pds_integer("16#FFFFFFFFFFFFFFFF#"), -1);
  EXPECT_EQ(parse_pds_integer("8#17#"), 15);
  EXPECT_EQ(parse_pds_integer("9223372036854775807"), std::numeric_limits<int64>::max());
  EXPECT_EQ(parse_pds_integer("-9223372036854775808"), std::numeric_limits<int64>::min());
  for (char const* bad : {"", "-", "1.5", "12a", "99999999999999999999", "17#1#", "16#FF", "16##",
                          "#1#", "--1", "+-1", "0x10"})
    EXPECT_EQ(parse_pds_integer(bad), std::nullopt) << bad;
  EXPECT_EQ(parse_pds_real("1.5E3"), 1500.0);
  EXPECT_EQ(parse_pds_real("-0.25"), -0.25);
  EXPECT_EQ(parse_pds_real("+3"), 3.0);
  EXPECT_EQ(parse_pds_real("16#10#"), 16.0);
  for (char const* bad : {"", "abc", "1.5.2", "1e", "N/A"}) EXPECT_EQ(parse_pds_real(bad), std::nullopt) << bad;
}

TEST(PDSLabel, TypedLookupErrorsNameTheKey) {
  PDSLabel l = parse("A = abc\nOBJECT = IMAGE\n LINES = 1.5\nEND_OBJECT\nEND\n");
  try {
    l.get<int64>("IMAGE.LINES");
    FAIL();
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("IMAGE.LINES"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.lbl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(l.get<double>("A"), IOErr);
  try {
    l.get<int64>("IMAGE.BANDS");
    FAIL();
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("missing keyword IMAGE.BANDS"), std::string::npos) << e.what();
  }
}

TEST(PDSLabel, MalformedLabelsAreRefused) {
  struct Case { char const* text; char const* reason; };
  Case const cases[] = {
      {"A = 1\n", "no END"},
      {"", "no END"},
      {"OBJECT = IMAGE\nLINES = 1\nEND\n", "not closed"},
      {"END_OBJECT = IMAGE\nEND\n", "without a matching"},
      {"OBJECT = IMAGE\nEND_GROUP = IMAGE\nEND\n", "without a matching"},
      {"A = \"never closed\nEND\n", "unterminated string"},
      {"A = 'never closed\nEND\n", "unterminated symbol"},
      {"/* never closed\nEND\n", "unterminated comment"},
      {"A = 5 <BYTES\nEND\n", "unterminated unit"},
      {"A = (1, 2\nEND\n", "expected , or )"},
      {"A = {1 2}\nEND\n", "expected , or }"},
      {"A 1\nEND\n", "expected = after A"},
      {"= 1\nEND\n", "expected a keyword"},
      {"A =\n", "expected a value"},
      {"A = )\nEND\n", "expected a value"},
      {"OBJECT = (1)\nEND\n", "expected a name"},
      {"\x89PNG\r\n\x1a\n", "not a text label"},
      {"A = 1 > 2\nEND\n", "unexpected >"},
  };
  for (Case const& c : cases) {
    std::string const msg = parse_error(c.text);
    EXPECT_NE(msg.find(c.reason), std::string::npos) << "label: " << c.text << "\nmessage: " << msg;
    EXPECT_NE(msg.find("test.lbl"), std::string::npos) << msg;
  }
  EXPECT_NE(parse_error("A = 1\nB = 2\nC 3\nEND\n").find("line 3"), std::string::npos);
}

TEST(PDSLabel, NestingAndSizeAreCapped) {
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "OBJECT = O\n";
  for (int i = 0; i < 100; ++i) deep += "END_OBJECT\n";
  EXPECT_NE(parse_error(deep + "END\n").find("nested too deeply"), std::string::npos);
  std::string lists = "A = " + std::string(100, '(') + "1" + std::string(100, ')') + "\nEND\n";
  EXPECT_NE(parse_error(lists).find("nested too deeply"), std::string::npos);
  // Depth just within the cap parses.
  std::string ok;
  for (int i = 0; i < PDSLabel::max_depth; ++i) ok += "GROUP = G\n";
  ok += "X = 5\n";
  for (int i = 0; i < PDSLabel::max_depth; ++i) ok += "END_GROUP\n";
  PDSLabel l = parse(ok + "END\n");
  std::string path;
  for (int i = 0; i < PDSLabel::max_depth; ++i) path += "G.";
  EXPECT_EQ(l.get<int64>(path + "X"), 5);
  // An END past max_label_bytes is not seen.
  std::string big = "A = \"" + std::string(PDSLabel::max_label_bytes, 'x') + "\"\nEND\n";
  EXPECT_NE(parse_error(big).find("unterminated string"), std::string::npos);
  std::string longer = std::string(PDSLabel::max_label_bytes, ' ') + "END\n";
  EXPECT_NE(parse_error(longer).find("no END"), std::string::npos);
}

TEST(PDSLabel, AdversarialTextParsesQuickly) {
  // Patterns that would be quadratic in a naive tokenizer: many units or comments with no
  // line break, many unclosed brackets.
  auto const start = std::chrono::steady_clock::now();
  std::string units = "A = 1";
  while (units.size() < PDSLabel::max_label_bytes) units += " <u>";
  EXPECT_NE(parse_error(units).find("line 1"), std::string::npos);
  std::string many = "";
  while (many.size() < PDSLabel::max_label_bytes) many += "K = (1, 2, \"s\") /* c */\n";
  EXPECT_NE(parse_error(many).find("no END"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

} // namespace
