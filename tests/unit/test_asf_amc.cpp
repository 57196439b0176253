#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/text.h"
#include "core/database/import.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

struct AcclaimCase {
  const char* asf;
  const char* amc;
  int frames;
};

class AcclaimTest : public ::testing::TestWithParam<AcclaimCase> {};

TEST_P(AcclaimTest, ReadsEveryFrame) {
  MG_REQUIRE_SHARED_DATA();
  const auto& c = GetParam();
  const AcclaimData d = read_asf_amc(test::data_file(c.asf), test::data_file(c.amc));
  EXPECT_EQ(d.motion.frames, c.frames);
  EXPECT_EQ(d.asf.skeleton.joint_count(), 31);  // root + 30 bones
  EXPECT_DOUBLE_EQ(d.motion.rate_hz, 120.0);
  EXPECT_EQ(d.first_frame, 1);
  EXPECT_NEAR(d.asf.metres_per_unit, 0.0254 / 0.45, 1e-12);
}

// Reference forward kinematics written straight from the Acclaim definition, in each bone's own
// axis frame (the way the CMU viewer draws), with its own parsing of the AMC values:
//   R(b) = R(parent) * C(parent)^-1 * C(b) * M(b),  tip(b) = start(b) + R(b) C(b)^-1 dir(b) len(b).
struct RefBone {
  std::string name, parent;
  Eigen::Vector3d dir;
  double len = 0;
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  std::vector<std::string> dofs;
};

Eigen::Matrix3d rot(char axis, double deg) {
  const double t = deg * M_PI / 180, c = std::cos(t), s = std::sin(t);
  Eigen::Matrix3d m;
  if (axis == 'x')
    m << 1, 0, 0, 0, c, -s, 0, s, c;
  else if (axis == 'y')
    m << c, 0, s, 0, 1, 0, -s, 0, c;
  else
    m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

std::map<std::string, RefBone> ref_parse_asf(const std::string& text) {
  std::map<std::string, RefBone> bones;
  std::istringstream in(text);
  std::string line, section;
  RefBone cur;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key.empty()) continue;
    if (key[0] == ':') {
      section = key;
      continue;
    }
    if (section == ":bonedata") {
      if (key == "begin")
        cur = RefBone{};
      else if (key == "name")
        ls >> cur.name;
      else if (key == "direction")
        ls >> cur.dir.x() >> cur.dir.y() >> cur.dir.z();
      else if (key == "length")
        ls >> cur.len;
      else if (key == "axis") {
        double a, b, c;
        ls >> a >> b >> c;
        cur.C = rot('z', c) * rot('y', b) * rot('x', a);  // "XYZ": X applied first
      } else if (key == "dof") {
        std::string d;
        while (ls >> d) cur.dofs.push_back(d);
      } else if (key == "end")
        bones[cur.name] = cur;
    } else if (section == ":hierarchy" && key != "begin" && key != "end") {
      std::string child;
      while (ls >> child) bones[child].parent = key;
    }
  }
  return bones;
}

// World positions of every bone's tip for AMC frame `frame` (1-based), in file units.
std::map<std::string, Eigen::Vector3d> ref_fk(const std::map<std::string, RefBone>& bones, const std::string& amc,
                                              int frame) {
  std::map<std::string, std::vector<double>> values;
  std::istringstream in(amc);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || line[0] == ':') continue;
    std::istringstream ls(line);
    std::string name;
    ls >> name;
    if (std::isdigit(static_cast<unsigned char>(name[0]))) {
      if (inside) break;
      inside = std::stoi(name) == frame;
      continue;
    }
    if (!inside) continue;
    double v;
    while (ls >> v) values[name].push_back(v);
  }
  const auto& root = values.at("root");
  const Eigen::Vector3d root_pos(root[0], root[1], root[2]);
  const Eigen::Matrix3d root_R = rot('z', root[5]) * rot('y', root[4]) * rot('x', root[3]);
  std::map<std::string, Eigen::Matrix3d> R{{"root", root_R}};
  std::map<std::string, Eigen::Matrix3d> C{{"root", Eigen::Matrix3d::Identity()}};
  std::map<std::string, Eigen::Vector3d> tip{{"root", root_pos}};
  // Resolve parents first by repeated passes (the hierarchy is small).
  for (std::size_t pass = 0; pass < bones.size(); ++pass) {
    for (const auto& [name, b] : bones) {
      if (tip.count(name) || !tip.count(b.parent)) continue;
      Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
      const auto it = values.find(name);
      for (std::size_t i = 0; i < b.dofs.size() && it != values.end(); ++i)
        M = rot(b.dofs[i][1], it->second[i]) * M;  // first listed applied first
      R[name] = R[b.parent] * C[b.parent].transpose() * b.C * M;
      C[name] = b.C;
      tip[name] = tip[b.parent] + R[name] * b.C.transpose() * b.dir.normalized() * b.len;
    }
  }
  return tip;
}

TEST_P(AcclaimTest, WorldPositionsMatchTheAcclaimDefinition) {
  MG_REQUIRE_SHARED_DATA();
  const auto& c = GetParam();
  const std::string asf_text = read_file(test::data_file(c.asf));
  const std::string amc_text = read_file(test::data_file(c.amc));
  const AcclaimData d = read_asf_amc(test::data_file(c.asf), test::data_file(c.amc));
  const auto bones = ref_parse_asf(asf_text);
  const Skeleton& sk = d.asf.skeleton;
  for (int frame : {1, c.frames / 2, c.frames}) {
    const auto ref = ref_fk(bones, amc_text, frame);
    const WorldPose pose = forward_kinematics(sk, d.motion, frame - 1);
    int compared = 0;
    for (int j = 0; j < sk.size(); ++j) {
      const Joint& jt = sk.joints[ix(j)];
      // Our joint for bone b sits at b's start = the tip of b's parent; end sites at b's tip.
      std::string bone =
          jt.end_site ? jt.name.substr(0, jt.name.size() - 4) : (jt.parent < 0 ? "root" : bones.at(jt.name).parent);
      const Eigen::Vector3d expect = ref.at(bone) * d.asf.metres_per_unit;
      EXPECT_LT((pose.positions[ix(j)] - expect).norm(), 1e-9) << jt.name << " frame " << frame;
      ++compared;
    }
    EXPECT_EQ(compared, sk.size());
  }
}

TEST_P(AcclaimTest, ExportToBvhKeepsWorldPositionsWithinATenthOfAMillimetre) {
  MG_REQUIRE_SHARED_DATA();
  const auto& c = GetParam();
  const AcclaimData d = read_asf_amc(test::data_file(c.asf), test::data_file(c.amc));
  const auto dir = test::scratch_dir("asf_to_bvh");
  write_bvh(dir / "out.bvh", d.asf.skeleton, d.motion, 0.01);  // centimetres
  BvhOptions cm;
  cm.metres_per_unit = 0.01;
  const BvhData b = read_bvh(dir / "out.bvh", cm);
  ASSERT_EQ(b.motion.frames, d.motion.frames);
  const auto pa = world_positions(d.asf.skeleton, d.motion), pb = world_positions(b.skeleton, b.motion);
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  EXPECT_LT(worst, 1e-4) << "metres";
}

INSTANTIATE_TEST_SUITE_P(
    Shared, AcclaimTest,
    ::testing::Values(AcclaimCase{"cmu-asf-amc/07-walk.asf", "cmu-asf-amc/07_05-walk.amc", 517},
                      AcclaimCase{"cmu-asf-amc/09-run.asf", "cmu-asf-amc/09_06-run.amc", 141},
                      AcclaimCase{"cmu-asf-amc/131-dance.asf", "cmu-asf-amc/131_04-dance.amc", 1086},
                      AcclaimCase{"cmu-asf-amc/135-martialArts.asf", "cmu-asf-amc/135_06-martialArts.amc", 3261},
                      AcclaimCase{"hdm05/HDM_dg.asf", "hdm05/HDM_dg_06-03_03_120.amc", 202}),
    [](const auto& p) {
      std::string n = std::filesystem::path(p.param.amc).stem().string();
      for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

const char* kAsf =
    ":version 1.10\n:name t\n:units\n  mass 1.0\n  length 1\n  angle rad\n:root\n   order TX TY TZ RZ RY RX\n"
    "   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n:bonedata\n  begin\n     id 1\n     name up\n"
    "     direction 0 1 0\n     length 10\n     axis 0 0 0 XYZ\n    dof rz\n  end\n:hierarchy\n  begin\n"
    "    root up\n  end\n";

TEST(Acclaim, RadiansUnitsAndRootOrder) {
  const AsfData asf = parse_asf(kAsf, "t.asf");
  EXPECT_TRUE(asf.radians);
  EXPECT_NEAR(asf.metres_per_unit, 0.0254, 1e-12);
  ASSERT_EQ(asf.skeleton.size(), 3);  // root, up, up_End
  const AcclaimData d = parse_amc(":FULLY-SPECIFIED\n1\nroot 1 2 3 0 0 0\nup 1.5707963267948966\n", "t.amc", asf);
  const WorldPose p = forward_kinematics(asf.skeleton, d.motion, 0);
  const Eigen::Vector3d root(0.0254, 0.0508, 0.0762);
  EXPECT_LT((p.positions[1] - root).norm(), 1e-12);
  // rz = 90 degrees turns the bone from +Y to -X.
  EXPECT_LT((p.positions[2] - (root + Eigen::Vector3d(-0.254, 0, 0))).norm(), 1e-12);
}

TEST(Acclaim, ErrorsNameTheLine) {
  const AsfData asf = parse_asf(kAsf, "t.asf");
  auto err = [&](const std::string& amc) { return test::parse_error_of([&] { parse_amc(amc, "t.amc", asf); }); };
  EXPECT_EQ(err("1\nroot 1 2 3 0 0 0\nup 1 2\n"), "t.amc:line 3: bone 'up' has 1 dofs in the ASF but 2 values here");
  EXPECT_EQ(err("1\nroot 1 2 3 0 0 0\nleg 1\n"), "t.amc:line 3: bone 'leg' is not in the skeleton");
  EXPECT_EQ(err("1\nroot 1 2 3 0 0 x\n"), "t.amc:line 2: expected a number for 'root', found 'x'");
  EXPECT_EQ(err("1\nroot 1 2 3 0 0 0\n3\nroot 1 2 3 0 0 0\n"), "t.amc:line 3: expected frame number 2, found 3");
  EXPECT_EQ(err("1\n2\n"), "t.amc:line 2: frame 1 has no bone values");
  EXPECT_EQ(err("root 1 2 3 0 0 0\n"), "t.amc:line 1: bone values before the first frame number");
  try {
    parse_asf(":root\n:bonedata\n  begin\n    name a\n    length -3\n", "bad.asf");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "bad.asf:line 5: bone length out of range");
  }
}

TEST(Acclaim, AmcWithoutAsfBesideItIsAClearError) {
  const auto dir = test::scratch_dir("lonely_amc");
  write_file_atomic(dir / "x.amc", ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n");
  EXPECT_FALSE(find_skeleton_for(dir / "x.amc"));
}

}  // namespace
}  // namespace mg
