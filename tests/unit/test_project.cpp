#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/database/take_sync.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(Project, SavedProjectsReopenIdentically) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("project_roundtrip");
  Project p = project_from_manifest(test::small_utd_manifest(dir, 8));
  ASSERT_EQ(p.takes.size(), 8u);
  p.database.rate_hz = 30;
  p.database.points = {"right_wrist", "head"};
  p.database.point_weights = {2.0, 1.0};
  p.takes[0].sensors[0].sync = {SensorSync::Source::manual, -0.125, 1.001, 0.4};
  p.takes[1].labels.push_back({"wave_peak", 10, 20});
  p.takes[2].sensors[0].orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  save_project(p, dir / "a.mgproj");
  const Project q = load_project(dir / "a.mgproj");
  save_project(const_cast<Project&>(q), dir / "b.mgproj");
  EXPECT_EQ(read_file(dir / "a.mgproj"), read_file(dir / "b.mgproj"));
  EXPECT_EQ(q.takes[0].motion, p.takes[0].motion);
  EXPECT_EQ(q.takes[0].sensors[0].sync.source, SensorSync::Source::manual);
  EXPECT_DOUBLE_EQ(q.takes[0].sensors[0].sync.offset_s, -0.125);
  EXPECT_EQ(q.takes[1].labels.back().name, "wave_peak");
  EXPECT_NEAR(Eigen::AngleAxisd(q.takes[2].sensors[0].orientation).angle(), 0.3, 1e-12);
  EXPECT_EQ(q.database.points, p.database.points);
  // Paths are stored relative to the project file.
  const std::string text = read_file(dir / "a.mgproj");
  EXPECT_EQ(text.find(dir.string()), std::string::npos);
  EXPECT_NE(text.find("\"format_version\": 1"), std::string::npos);
}

// The search settings and the evaluation setup are the project's: saved as typed JSON (numbers,
// booleans, lists), reopened identically under any locale, and a stored value out of range is
// refused with the file, the key and the range.
TEST(Project, SearchSettingsAndEvaluationSetupAreStoredAndChecked) {
  const auto dir = test::scratch_dir("project_settings");
  Project p;
  p.search = parse_search_settings(SearchMode::paper, {"csw=24"});
  p.search =
      parse_search_settings(SearchMode::match, {"margin=0.7", "tempi=0.9,1.1", "interrupt=false", "hold=7"}, p.search);
  p.search.match.fillers = {"wave", "clap"};
  p.evaluation.train = "subject=1;trial=1,2";
  p.evaluation.test = "subject=1;trial=3,4";
  p.evaluation.actions = {"boxing", "throw"};
  p.evaluation.unknown = {"jog"};
  p.evaluation.filler_train = "subject=1";
  p.evaluation.seed = 7;
  p.evaluation.rest_s = 2.5;
  save_project(p, dir / "p.mgproj");
  const std::string text = read_file(dir / "p.mgproj");
  EXPECT_NE(text.find("\"margin\": 0.7"), std::string::npos) << text;  // a number, not a text
  EXPECT_NE(text.find("\"interrupt\": false"), std::string::npos) << text;
  Project q;
  {
    test::GermanNumericLocale german;
    ASSERT_TRUE(german.active());
    q = load_project(dir / "p.mgproj");
  }
  EXPECT_TRUE(q.search == p.search);
  EXPECT_EQ(q.search.mode, SearchMode::match);
  EXPECT_EQ(q.search.paper.csw, 24);
  EXPECT_DOUBLE_EQ(q.search.match.margin, 0.7);
  EXPECT_EQ(q.search.match.fillers, p.search.match.fillers);
  EXPECT_TRUE(q.evaluation == p.evaluation);
  EXPECT_EQ(project_to_json(q, dir), project_to_json(p, dir));
  // A project without the sections (written before them) has the defaults.
  const Project old =
      project_from_json(R"({"format_version": 1, "database": {"rate_hz": 60}, "takes": []})", "old.mgproj", dir);
  EXPECT_TRUE(old.search == SearchSettings{});
  EXPECT_TRUE(old.evaluation == EvaluationSetup{});
  auto refusal = [&](const std::string& search) {
    try {
      project_from_json(R"({"format_version": 1, "database": {"rate_hz": 60}, "takes": [], "search": )" + search + "}",
                        "bad.mgproj", dir);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(refusal(R"({"match": {"window_s": 100000}})").find("window_s must lie in (0, 5]"), std::string::npos)
      << refusal(R"({"match": {"window_s": 100000}})");
  EXPECT_NE(refusal(R"({"match": {"margni": 0.7}})").find("no setting 'margni'"), std::string::npos);
  EXPECT_NE(refusal(R"({"match": {"margin": "wide"}})").find("search.match.margin must be a number"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"mode": "fast"})").find("unknown search mode 'fast'"), std::string::npos);
  EXPECT_EQ(refusal(R"({"match": {"window_s": 100000}})").rfind("bad.mgproj", 0), 0u);
}

// Review marks are the project's: saved only once there are any (older projects stay byte for
// byte), reopened identically, and a bad mark, a frame that is negative, no whole number or
// absurd, or a transition reviewed twice is refused naming the file.
TEST(Project, TransitionReviewsAreStoredAndChecked) {
  const auto dir = test::scratch_dir("project_reviews");
  Project p;
  save_project(p, dir / "none.mgproj");
  EXPECT_EQ(read_file(dir / "none.mgproj").find("reviews"), std::string::npos);
  p.reviews.push_back({"walk", 120, "run", 30, TransitionReview::Mark::accepted, ""});
  p.reviews.push_back({"run", 10, "walk", 0, TransitionReview::Mark::rejected, "the left foot slides"});
  save_project(p, dir / "p.mgproj");
  const Project q = load_project(dir / "p.mgproj");
  ASSERT_EQ(q.reviews.size(), 2u);
  EXPECT_EQ(q.reviews[1].mark, TransitionReview::Mark::rejected);
  EXPECT_EQ(q.reviews[1].note, "the left foot slides");
  EXPECT_TRUE(q.reviews[0].same_transition(p.reviews[0]));
  EXPECT_FALSE(q.reviews[0].same_transition(p.reviews[1]));
  EXPECT_EQ(project_to_json(q, dir), project_to_json(p, dir));
  EXPECT_EQ(edits_lost(p, Project{}), std::vector<std::string>{"the transition reviews"});
  auto refusal = [&](const std::string& reviews) {
    try {
      project_from_json(
          R"({"format_version": 1, "database": {"rate_hz": 60}, "takes": [], "reviews": )" + reviews + "}",
          "bad.mgproj", dir);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string one = R"({"from_take": "a", "from_frame": 1, "to_take": "b", "to_frame": 2, "mark": "accepted"})";
  EXPECT_EQ(refusal("[" + one + "]"), "(accepted)");
  EXPECT_NE(refusal("[" + one + ", " + one + "]").find("reviewed twice"), std::string::npos);
  EXPECT_NE(refusal(R"([{"from_take": "a", "from_frame": 1, "to_take": "b", "to_frame": 2, "mark": "maybe"}])")
                .find("neither accepted nor rejected"),
            std::string::npos);
  EXPECT_NE(refusal(R"([{"from_take": "a", "from_frame": -1, "to_take": "b", "to_frame": 2, "mark": "accepted"}])")
                .find("review from_frame is -1, expected 0 to"),
            std::string::npos);
  EXPECT_NE(refusal(R"([{"from_take": "a", "from_frame": 1e300, "to_take": "b", "to_frame": 2, "mark": "accepted"}])")
                .find("review from_frame must be a whole number"),
            std::string::npos);
  EXPECT_NE(
      refusal(R"([{"from_take": "a", "from_frame": 1, "to_take": "b", "to_frame": 99999999999, "mark": "accepted"}])")
          .find("review to_frame is 99999999999"),
      std::string::npos);
  EXPECT_EQ(refusal(R"({"a": 1})").rfind("bad.mgproj", 0), 0u);
}

TEST(Project, MovingTheFolderKeepsItWorking) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("project_move");
  Project p = project_from_manifest(test::small_utd_manifest(dir, 2));
  std::filesystem::create_directories(dir / "sub");
  save_project(p, dir / "sub" / "p.mgproj");
  const Project q = load_project(dir / "sub" / "p.mgproj");
  EXPECT_TRUE(std::filesystem::exists(q.takes[0].motion)) << q.takes[0].motion;
  EXPECT_EQ(load_take(q.takes[1]).sensors.size(), 1u);
}

TEST(Project, FixtureProjectLoadsItsTake) {
  const Project p = load_project(std::string(MG_FIXTURES_DIR) + "/t_pose.mgproj");
  ASSERT_EQ(p.takes.size(), 1u);
  const Take t = load_take(p.takes[0]);
  EXPECT_EQ(t.frames(), 3);
  EXPECT_EQ(t.labels.at(0).name, "t_pose");
  EXPECT_EQ(t.metadata.at("performer"), "fixture");
  const Database db = build_database(p);
  EXPECT_EQ(db.point_count(), 19);
  EXPECT_EQ(db.frames, 6);  // 0.1 s at 60 Hz
}

TEST(Project, CorruptFilesGetAClearErrorAndAreLeftAlone) {
  const auto dir = test::scratch_dir("project_corrupt");
  const std::string broken = "{\"format_version\": 1, \"takes\": [ {\"name\": \"x\",";
  write_file_atomic(dir / "broken.mgproj", broken);
  const std::string msg = test::parse_error_of([&] { load_project(dir / "broken.mgproj"); });
  EXPECT_NE(msg.find("broken.mgproj:byte"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not valid JSON"), std::string::npos) << msg;
  EXPECT_EQ(read_file(dir / "broken.mgproj"), broken);

  // Found by fuzz_project: a number beyond every JSON number type.
  write_file_atomic(dir / "huge.mgproj", "{\"format_version\": 4440444E4444}");
  EXPECT_NE(test::parse_error_of([&] { load_project(dir / "huge.mgproj"); }).find("not valid JSON"), std::string::npos);
  write_file_atomic(dir / "float.mgproj",
                    "{\"format_version\": 4.4e19, \"database\": {\"rate_hz\": 60}, \"takes\": []}");
  EXPECT_NE(test::parse_error_of([&] {
              load_project(dir / "float.mgproj");
            }).find("format_version must be a small whole number"),
            std::string::npos);
  write_file_atomic(dir / "newer.mgproj", "{\"format_version\": 99, \"database\": {\"rate_hz\": 60}, \"takes\": []}");
  EXPECT_EQ(test::parse_error_of([&] { load_project(dir / "newer.mgproj"); }),
            (dir / "newer.mgproj").string() +
                ": written by a newer Motion Graph Studio (format_version 99, this one reads up to 1)");
  write_file_atomic(dir / "other.mgproj", "[1, 2, 3]");
  EXPECT_EQ(test::parse_error_of([&] { load_project(dir / "other.mgproj"); }),
            (dir / "other.mgproj").string() + ": not a Motion Graph Studio project (no format_version)");
  write_file_atomic(dir / "types.mgproj",
                    "{\"format_version\": 1, \"database\": {\"rate_hz\": \"fast\"}, \"takes\": []}");
  EXPECT_EQ(test::parse_error_of([&] { load_project(dir / "types.mgproj"); }),
            (dir / "types.mgproj").string() + ": database rate_hz must be a number");
  write_file_atomic(dir / "rate.mgproj", "{\"format_version\": 1, \"database\": {\"rate_hz\": -5}, \"takes\": []}");
  EXPECT_EQ(test::parse_error_of([&] { load_project(dir / "rate.mgproj"); }),
            (dir / "rate.mgproj").string() + ": database rate_hz is -5, expected 1 to 1000");
}

TEST(Project, SynchronisationKeepsManualOffsetsAndReplacesUnsureOnes) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("project_sync");
  Project p = project_from_manifest(test::small_utd_manifest(dir, 24));
  p.takes[3].sensors[0].sync = {SensorSync::Source::manual, 0.2, 1.0, 0.0};
  const auto reports = synchronise_project(p, {}, false, 2);
  ASSERT_EQ(reports.size(), 24u);
  int confident = 0;
  for (const auto& r : reports) {
    EXPECT_TRUE(r.error.empty()) << r.error;
    confident += r.result.confidence >= kMinSyncConfidence;
  }
  EXPECT_GT(confident, 3);
  EXPECT_TRUE(reports[3].kept_manual);
  EXPECT_DOUBLE_EQ(p.takes[3].sensors[0].sync.offset_s, 0.2);
  for (std::size_t i = 0; i < p.takes.size(); ++i) {
    if (i == 3) continue;
    EXPECT_EQ(p.takes[i].sensors[0].sync.source, SensorSync::Source::automatic);
    // Unsure estimates take the confident ones' median: all land within half a second.
    EXPECT_LT(std::abs(p.takes[i].sensors[0].sync.offset_s), 0.5) << p.takes[i].name;
  }
  // Parallel and serial runs agree.
  Project serial = project_from_manifest(dir / "manifest.csv");
  serial.takes[3].sensors[0].sync = {SensorSync::Source::manual, 0.2, 1.0, 0.0};
  synchronise_project(serial, {}, false, 1);
  for (std::size_t i = 0; i < p.takes.size(); ++i)
    EXPECT_DOUBLE_EQ(serial.takes[i].sensors[0].sync.offset_s, p.takes[i].sensors[0].sync.offset_s);
}

}  // namespace
}  // namespace mg
