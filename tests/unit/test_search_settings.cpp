// The search settings as text: parsed the same under every locale, every mistake named (unknown
// key, a key twice, a value that is no number of its kind or lies outside its range), and what
// is printed reads back to the same parameters.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/runtime/search_settings.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

std::string refusal(SearchMode mode, const std::vector<std::string>& kv) {
  try {
    parse_search_settings(mode, kv);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SearchSettings, DefaultsAreTheStructsAndTheDefaultModeIsOurs) {
  const SearchSettings s = parse_search_settings(SearchMode::match, {});
  EXPECT_EQ(s.mode, SearchMode::match);
  EXPECT_EQ(kDefaultSearchMode, SearchMode::match);
  EXPECT_EQ(SearchSettings{}.mode, SearchMode::match);
  EXPECT_TRUE(s == SearchSettings{});
  EXPECT_TRUE(search_settings_text(s).empty());
  EXPECT_EQ(s.match.margin, MatchParams{}.margin);
  EXPECT_EQ(search_mode_from_name("paper"), SearchMode::paper);
  EXPECT_EQ(search_mode_name(SearchMode::paper), "paper");
  EXPECT_THROW(search_mode_from_name("Match"), InvalidArgument);
  // Every key's default reads back as the struct's default.
  for (const SearchMode mode : {SearchMode::paper, SearchMode::match})
    for (const auto& i : search_setting_info(mode)) {
      const SearchSettings d = parse_search_settings(mode, {i.key + "=" + i.default_text});
      EXPECT_TRUE(search_settings_text(d).empty()) << i.key << "=" << i.default_text;
      EXPECT_FALSE(i.doc.empty()) << i.key;
    }
}

TEST(SearchSettings, ValuesReachTheirMembers) {
  const SearchSettings s = parse_search_settings(
      SearchMode::match, {"margin=0.7", "hold=5", "interrupt=off", "tempi=1, 1.5", "start_after_s=.6"});
  EXPECT_DOUBLE_EQ(s.match.margin, 0.7);
  EXPECT_EQ(s.match.hold, 5);
  EXPECT_FALSE(s.match.interrupt);
  EXPECT_EQ(s.match.tempi, (std::vector<double>{1.0, 1.5}));
  EXPECT_DOUBLE_EQ(s.match.start_after_s, 0.6);
  const SearchSettings p = parse_search_settings(SearchMode::paper, {"csw=20", "threshold=0.25"});
  EXPECT_EQ(p.mode, SearchMode::paper);
  EXPECT_EQ(p.paper.csw, 20);
  EXPECT_DOUBLE_EQ(p.paper.threshold, 0.25);
  // One line, as the editor's field holds it.
  const SearchSettings line = parse_search_settings_line(SearchMode::match, " margin=0.7;hold=5\tinterrupt=off ");
  EXPECT_DOUBLE_EQ(line.match.margin, 0.7);
  EXPECT_EQ(line.match.hold, 5);
  EXPECT_FALSE(line.match.interrupt);
}

// QApplication sets the user's locale on Unix, so under a German desktop strtod reads "0.7" as 0
// (and refused it before the settings were typed). The parser and the printer must not care.
TEST(SearchSettings, ReadAndWrittenTheSameUnderAGermanLocale) {
  test::GermanNumericLocale german;
  ASSERT_TRUE(german.active()) << "no German locale: install Debian's locales package";
  const SearchSettings s = parse_search_settings(SearchMode::match, {"margin=0.7", "tempi=0.9,1.1", "evidence=2.5"});
  EXPECT_DOUBLE_EQ(s.match.margin, 0.7);
  EXPECT_EQ(s.match.tempi, (std::vector<double>{0.9, 1.1}));
  EXPECT_EQ(search_settings_text(s), (std::vector<std::string>{"evidence=2.5", "margin=0.7", "tempi=0.9,1.1"}));
  for (const auto& i : search_setting_info(SearchMode::match))
    EXPECT_EQ(i.default_text.find(','),
              i.kind == SettingInfo::Kind::reals ? i.default_text.find(',') : std::string::npos)
        << i.key;
  EXPECT_NE(refusal(SearchMode::match, {"margin=0,7"}).find("'0,7' is not a number"), std::string::npos);
}

TEST(SearchSettings, MistakesAreNamed) {
  auto says = [](const std::vector<std::string>& kv, const std::string& part, SearchMode mode = SearchMode::match) {
    const std::string m = refusal(mode, kv);
    EXPECT_NE(m.find(part), std::string::npos) << "'" << m << "' does not say '" << part << "'";
  };
  says({"margin=0.7", "margin=0.8"}, "margin is given twice");
  says({"marign=0.7"}, "has no setting 'marign'");
  says({"marign=0.7"}, "margin");  // the keys it has are listed
  says({"csw=20"}, "the match search has no setting 'csw'");
  says({"interrupt=1"}, "the paper search has no setting 'interrupt'", SearchMode::paper);
  says({"fillers=wave"}, "has no setting 'fillers'");  // fillers are not a text key
  says({"margin"}, "expected KEY=VALUE");
  says({"=0.7"}, "expected KEY=VALUE");
  says({"threshold=x"}, "'x' is not a number");
  says({"threshold=nan"}, "'nan' is not a number");
  says({"threshold=inf"}, "'inf' is not a number");
  says({"hold=2.5"}, "hold takes a whole number");
  says({"hold=0"}, "hold must lie in [1, 600]");
  says({"window_s=100000"}, "window_s must lie in (0, 5]");
  says({"window_s=0"}, "window_s must lie in (0, 5]");
  says({"stability=1.5"}, "stability must lie in [0, 1]");
  says({"phase_s=-1"}, "phase_s must lie in [0, 10]");
  says({"margin=1.2"}, "margin must lie in (0, 1]");
  says({"interrupt=maybe"}, "'maybe' is not true or false");
  says({"tempi=1,,2"}, "'' is not a number");
  says({"tempi=5"}, "tempi must lie in [0.25, 4]");
  says({"tempi=1,1,1,1,1,1,1,1,1"}, "give 1 to 8 values");
  says({"csw=0"}, "csw must lie in [1, 600]", SearchMode::paper);
  // Typed parameters set in code or read from a file are checked by the same table.
  MatchParams bad;
  bad.hold_min = 0;
  EXPECT_THROW(check_params(bad), InvalidArgument);
  bad = MatchParams{};
  bad.tempi.clear();
  EXPECT_THROW(check_params(bad), InvalidArgument);
  bad = MatchParams{};
  bad.threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(check_params(bad), InvalidArgument);
  EXPECT_NO_THROW(check_params(MatchParams{}));
  EXPECT_NO_THROW(check_params(PaperParams{}));
}

// What is printed reads back to the same parameters: each key at a value other than its default.
TEST(SearchSettings, PrintedSettingsReadBackTheSame) {
  const std::vector<std::string> kv{"accept_q=0.9",
                                    "accept_scale=1.5",
                                    "align_gravity=true",
                                    "evidence=2",
                                    "fit=0.5",
                                    "gyro_weight=0.1",
                                    "hold=7",
                                    "hold_interrupt=9",
                                    "hold_min=3",
                                    "horizon_s=4.5",
                                    "interrupt=false",
                                    "margin=0.7",
                                    "onset_g=0.04",
                                    "phase_s=0.2",
                                    "stability=0.3",
                                    "start_after_s=0.6",
                                    "start_within_s=2",
                                    "still_g=0.02",
                                    "still_s=0.3",
                                    "tempi=0.9,1,1.1",
                                    "threshold=0.123456789",
                                    "track_window_s=0.5",
                                    "verify=2",
                                    "verify_s=0.3",
                                    "verify_window_s=0.4",
                                    "window_s=0.35"};
  const SearchSettings s = parse_search_settings(SearchMode::match, kv);
  EXPECT_EQ(search_settings_text(s), kv);
  EXPECT_EQ(search_setting_keys(SearchMode::match).size(), kv.size()) << "a key without a round-trip check here";
  const SearchSettings again = parse_search_settings(SearchMode::match, search_settings_text(s));
  EXPECT_TRUE(again == s);
  // The other mode's parameters and the fillers come from the base, not from the text.
  SearchSettings base = parse_search_settings(SearchMode::paper, {"csw=12"});
  base.match.fillers = {"wave"};
  const SearchSettings over = parse_search_settings(SearchMode::match, {"hold=3"}, base);
  EXPECT_EQ(over.paper.csw, 12);
  EXPECT_EQ(over.match.fillers, (std::vector<std::string>{"wave"}));
  EXPECT_EQ(over.fillers(), (std::vector<std::string>{"wave"}));
  base.mode = SearchMode::paper;
  EXPECT_TRUE(base.fillers().empty());
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {
// The Live dock's Responsiveness points are the settings whose lag and Type II the evaluation
// protocol reports (evidence=3; the defaults; start_after_s=0.6 with verify=1), and each is told back from them.
TEST(SearchSettings, ResponsivenessPointsAreTheDocumentedSettings) {
  MatchParams p;
  p.margin = 0.7;  // a hand-set value elsewhere is kept
  const MatchParams quick = with_responsiveness(p, Responsiveness::quick);
  const MatchParams sure = with_responsiveness(p, Responsiveness::sure);
  EXPECT_EQ(quick.evidence, 3.0);
  EXPECT_EQ(quick.start_after_s, 0.0);
  EXPECT_EQ(sure.evidence, 0.0);
  EXPECT_EQ(sure.start_after_s, 0.6);
  EXPECT_EQ(sure.verify, 1.0);
  EXPECT_EQ(quick.verify, 0.0);
  EXPECT_EQ(quick.margin, 0.7);
  EXPECT_EQ(parse_search_settings(SearchMode::match, {"evidence=3"}).match.evidence, quick.evidence);
  EXPECT_EQ(responsiveness_of(quick), static_cast<int>(Responsiveness::quick));
  EXPECT_EQ(responsiveness_of(MatchParams{}), static_cast<int>(Responsiveness::balanced));
  EXPECT_EQ(responsiveness_of(sure), static_cast<int>(Responsiveness::sure));
  MatchParams both = quick;
  both.start_after_s = 0.6;
  EXPECT_EQ(responsiveness_of(both), -1) << "set by hand: on no point";
  EXPECT_EQ(responsiveness_name(Responsiveness::sure), "sure");
  // A preset with --set keys over it: the keys given keep their values, the rest is the point's.
  MatchParams given = p;
  given.verify = 0.3;
  given.hold = 7;
  const MatchParams over = with_responsiveness(given, Responsiveness::sure, {"verify=0.3", "hold=7"});
  EXPECT_EQ(over.verify, 0.3);
  EXPECT_EQ(over.start_after_s, 0.6);
  EXPECT_EQ(over.hold, 7);
  EXPECT_EQ(with_responsiveness(given, Responsiveness::sure, {}).verify, 1.0);
  const std::vector<std::string> keys = search_setting_keys(SearchMode::match);
  for (const auto& key : responsiveness_keys()) EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
}
}  // namespace
}  // namespace mg
