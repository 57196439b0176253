#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/base/text.h"

namespace mg::text {

TEST(Text, NumbersAreStrictAndFinite) {
  EXPECT_EQ(to_double(" 1.5 "), 1.5);
  EXPECT_EQ(to_double("+2e3"), 2000.0);
  EXPECT_EQ(to_double("-7.80787"), -7.80787);
  EXPECT_FALSE(to_double("1.5x"));
  EXPECT_FALSE(to_double(""));
  EXPECT_FALSE(to_double("nan"));
  EXPECT_FALSE(to_double("inf"));
  EXPECT_FALSE(to_double("1e999"));
  EXPECT_EQ(to_int("2925"), 2925);
  EXPECT_FALSE(to_int("29.5"));
}

TEST(Text, LinesHandleLfCrlfAndCr) {
  LineReader r("a\r\nb\nc\rd");
  std::string_view l;
  std::vector<std::string> got;
  while (r.next(l)) got.emplace_back(l);
  EXPECT_EQ(got, (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(r.line_number(), 4);
}

TEST(Text, CsvQuotesAndBlanks) {
  EXPECT_EQ(split_csv("a, \"b,c\" ,\"d\"\"e\",\r"), (std::vector<std::string>{"a", "b,c", "d\"e", ""}));
  EXPECT_EQ(split_csv(",,UTD:head,,").size(), 5u);
}

TEST(Text, TokenizerTracksLines) {
  Tokenizer t("A B\n\n C\r\nD");
  EXPECT_EQ(t.next(), "A");
  EXPECT_EQ(t.line(), 1);
  EXPECT_EQ(t.next(), "B");
  EXPECT_EQ(t.next(), "C");
  EXPECT_EQ(t.line(), 3);
  EXPECT_EQ(t.next(), "D");
  EXPECT_EQ(t.line(), 4);
  EXPECT_TRUE(t.at_end());
  EXPECT_EQ(t.next(), "");
}

TEST(Text, ByteOrderMarkIsDropped) {
  EXPECT_EQ(strip_utf8_bom("\xEF\xBB\xBFtime_s,acc_x"), "time_s,acc_x");
  EXPECT_EQ(strip_utf8_bom("time_s"), "time_s");
  EXPECT_EQ(strip_utf8_bom("\xEF"), "\xEF");
}

TEST(Text, SanitizeReplacesInvalidUtf8) {
  EXPECT_EQ(sanitize_utf8("Gr\xC3\xBC\xC3\x9F"), "Gr\xC3\xBC\xC3\x9F");
  EXPECT_EQ(sanitize_utf8("a\xFF\xC3z"), "a??z");
  EXPECT_EQ(sanitize_utf8(std::string("a\0b", 3)), "a?b");
}

TEST(Errors, ParseErrorNamesFileAndPlace) {
  EXPECT_STREQ(ParseError("x.bvh", FileLocation::at_line(12), "expected OFFSET").what(),
               "x.bvh:line 12: expected OFFSET");
  EXPECT_STREQ(ParseError("y.c3d", FileLocation::at_byte(512), "bad").what(), "y.c3d:byte 512: bad");
  EXPECT_STREQ(ParseError("z", {}, "file not found").what(), "z: file not found");
}

// RFC 4648's test vectors; CSV fields that read back through split_csv; HTML escaping.
TEST(Text, Base64CsvFieldsAndHtmlEscaping) {
  using mg::text::base64;
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
  const std::vector<std::string> fields{"plain", "a,b", "say \"hi\"", "", "x;y", "last"};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + mg::text::csv_field(fields[i]);
  EXPECT_EQ(mg::text::csv_field("plain"), "plain");
  EXPECT_EQ(mg::text::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(mg::text::csv_field("two\nlines"), "\"two\nlines\"");
  const auto back = mg::text::split_csv(line);
  ASSERT_EQ(back.size(), fields.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i], fields[i]);
  EXPECT_EQ(mg::text::html_escape("<a href=\"x\">Tom & 'Jerry'</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;");
}

}  // namespace mg::text
