// Unit tests of the scene reader: defaults, overrides, CSV bodies, resolved scene, key reference.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coupler/ScenePlan.hpp"
#include "io/ConfigError.hpp"
#include "io/SceneConfig.hpp"

namespace {

using dlm::io::ConfigError;
using dlm::io::parse_scene;

const std::string kDry = R"({"name": "t", "domain": {"lx": 1, "ly": 1},
  "time": {"end": 1, "dt": 0.01},
  "particles": {"list": [{"x": 0.5, "y": 0.5, "radius": 0.1}]}})";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SceneConfig, DefaultsAreFilledAndDrySceneHasNoFluid) {
  const auto c = parse_scene(kDry, "t.json");
  EXPECT_FALSE(c.scene.fluid.has_value());
  ASSERT_TRUE(c.scene.particles.has_value());
  const auto& p = *c.scene.particles;
  ASSERT_EQ(p.bodies.size(), 1u);
  EXPECT_EQ(p.bodies[0].shape.name, "disk");
  EXPECT_DOUBLE_EQ(p.bodies[0].density, 1.01);
  EXPECT_DOUBLE_EQ(p.lx, 1.0);
  EXPECT_DOUBLE_EQ(p.gravity[1], -981.0);
  EXPECT_EQ(p.collision.name, "glowinski");
  EXPECT_TRUE(c.output.fields.empty());  // no fluid, no fields
  // The resolved scene lists defaults it did not get.
  EXPECT_NE(c.resolved_json.find("\"stiffness_walls\""), std::string::npos);
  EXPECT_NE(c.resolved_json.find("\"substeps\": 10"), std::string::npos);
}

// A disk (r = 0.1, rho_s = 1.01) in a fluid of viscosity eta on a 1 x 1 box, h = 1/32.
std::string coupled(double eta, const std::string& extra_fluid = "",
                    const std::string& rigidity = "") {
  return R"({"name": "t", "domain": {"lx": 1, "ly": 1}, "time": {"end": 1, "dt": 0.01},
    "fluid": {"h": 0.03125, "viscosity": )" +
         std::to_string(eta) + extra_fluid + R"(},
    "particles": {"mesh_h": 0.046875, "list": [{"x": 0.5, "y": 0.5, "radius": 0.1}]})" +
         rigidity + "}";
}

TEST(SceneConfig, CouplingDecidesTheViscosityShares) {
  // Where the traction coupling carries a body (share >= 1/2) all of the viscosity goes into
  // Eq. 28 by default (alpha = 1, beta = 0: the traction's drag is consistent only then;
  // coupler/Scene.hpp); elsewhere the seed's 1/2, 1/2.
  const auto viscous = parse_scene(coupled(1.0), "t.json");  // Ar = 0.0785: creeping
  EXPECT_DOUBLE_EQ(viscous.scene.fluid->alpha, 1.0);
  EXPECT_DOUBLE_EQ(viscous.scene.fluid->beta, 0.0);
  EXPECT_NE(viscous.resolved_json.find("\"alpha\": 1.0"), std::string::npos);
  EXPECT_TRUE(viscous.warnings.empty());
  const auto inertial = parse_scene(coupled(0.01), "t.json");  // Ar = 785: share 0.061
  EXPECT_DOUBLE_EQ(inertial.scene.fluid->alpha, 0.5);
  const auto forced =
      parse_scene(coupled(0.01, "", R"(, "rigidity": {"coupling": "traction"})"), "t.json");
  EXPECT_DOUBLE_EQ(forced.scene.fluid->alpha, 1.0);
  EXPECT_TRUE(inertial.warnings.empty());
  // Given shares are kept; beta > 0 where the traction dominates is advice, not an error.
  const auto given = parse_scene(coupled(1.0, R"(, "alpha": 0.5, "beta": 0.5)"), "t.json");
  EXPECT_DOUBLE_EQ(given.scene.fluid->alpha, 0.5);
  ASSERT_EQ(given.warnings.size(), 1u);
  EXPECT_NE(given.warnings[0].find("/fluid/beta = 0.5 with the traction coupling"),
            std::string::npos)
      << given.warnings[0];
  // The seed's split coupling keeps the seed's shares; for creeping settling it is kept with
  // the warning that says why not; for inertial settling it is fine.
  const std::string split = R"(, "rigidity": {"coupling": "split"})";
  const auto creeping = parse_scene(coupled(1.0, "", split), "t.json");
  EXPECT_DOUBLE_EQ(creeping.scene.fluid->alpha, 0.5);
  ASSERT_EQ(creeping.warnings.size(), 1u);
  EXPECT_NE(creeping.warnings[0].find("/rigidity/coupling = split with body 0 (/particles/list/0) "
                                      "settling at Archimedes number 0.0785 < 200"),
            std::string::npos)
      << creeping.warnings[0];
  EXPECT_TRUE(parse_scene(coupled(0.01, "", split), "t.json").warnings.empty());
  // A fluid without bodies keeps the seed's shares below nu dt / h^2 = 1 and puts all of the
  // viscosity into Eq. 28 from there (its viscous solve of Eq. 29 would undo the
  // incompressibility).
  const auto fluid = [](const std::string& eta) {
    return parse_scene(R"({"domain": {"lx": 1, "ly": 1}, "time": {"dt": 0.01},
      "fluid": {"h": 0.03125, "viscosity": )" +
                           eta + "}}",
                       "t.json")
        .scene.fluid.value();
  };
  EXPECT_DOUBLE_EQ(fluid("0.0970").alpha, 0.5);  // nu dt / h^2 = 0.993
  EXPECT_DOUBLE_EQ(fluid("0.0970").beta, 0.5);
  EXPECT_DOUBLE_EQ(fluid("0.0980").alpha, 1.0);  // 1.004
  EXPECT_DOUBLE_EQ(fluid("0.0980").beta, 0.0);
  EXPECT_DOUBLE_EQ(fluid("1").alpha, 1.0);
}

TEST(SceneConfig, ResolvedSceneReadsBackToTheSameScene) {
  const auto a = parse_scene(kDry, "t.json");
  const auto b = parse_scene(a.resolved_json, "t.json");
  EXPECT_EQ(a.resolved_json, b.resolved_json);
}

TEST(SceneConfig, OverridesReplaceAndAddKeys) {
  const auto c = parse_scene(kDry, "t.json",
                             {"time.dt=0.005", "particles.list.0.radius=0.2",
                              "particles.integrator.model=cvode", "name=other"});
  EXPECT_DOUBLE_EQ(c.scene.time.dt, 0.005);
  EXPECT_DOUBLE_EQ(c.scene.particles->bodies[0].shape.parameters.number("radius"), 0.2);
  EXPECT_EQ(c.scene.particles->integrator.model.name, "cvode");
  EXPECT_EQ(c.scene.name, "other");
}

TEST(SceneConfig, ModelParametersAreReadThroughTheRegistry) {
  // The chosen model's own keys, with its defaults; a key of another model is accepted with a
  // warning and has no effect; a key no model declares is refused.
  const auto c =
      parse_scene(kDry, "t.json",
                  {"particles.collision.model=spring-dashpot",
                   "particles.collision.restitution=0.5", "particles.collision.range=0.02"});
  const auto& co = c.scene.particles->collision;
  EXPECT_EQ(co.name, "spring-dashpot");
  EXPECT_DOUBLE_EQ(co.parameters.number("restitution"), 0.5);
  EXPECT_DOUBLE_EQ(co.parameters.number("spring_stiffness"), 1e5);  // its default
  EXPECT_FALSE(co.parameters.has("range"));                         // glowinski's, ignored
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("/particles/collision/range belongs to "
                               "/particles/collision/model \"glowinski\""),
            std::string::npos)
      << c.warnings[0];
  EXPECT_EQ(c.resolved_json.find("\"range\""), std::string::npos);
  EXPECT_THROW(parse_scene(kDry, "t.json", {"particles.collision.stiffnes=1"}), ConfigError);
  const auto w = parse_scene(kDry, "t.json", {"particles.collision.restitution=2"});
  EXPECT_EQ(w.warnings.size(), 1u);  // not range-checked: it belongs to a model not chosen
  EXPECT_THROW(parse_scene(kDry, "t.json",
                           {"particles.collision.model=spring-dashpot",
                            "particles.collision.restitution=2"}),
               ConfigError);  // the chosen model's key is range-checked: (0, 1]
}

TEST(SceneConfig, PolygonBodiesInlineAndFromCsvUseTheParticlesGeometry) {
  // A square of side 0.2 (vertices relative to any origin; the centroid is put at (x, y)).
  const std::string square = R"({"name": "p", "domain": {"lx": 1, "ly": 1},
    "time": {"end": 1, "dt": 0.01}, "particles": {"mesh_h": 0.02, "list": [
      {"shape": "polygon", "vertices": [0, 0, 0.2, 0, 0.2, 0.2, 0, 0.2], "x": 0.5, "y": 0.5,
       "theta": 0.3}]}})";
  const auto c = parse_scene(square, "p.json");
  const auto& b = c.scene.particles->bodies[0];
  EXPECT_EQ(b.shape.name, "polygon");
  EXPECT_EQ(b.shape.parameters.list("vertices").size(), 8u);
  EXPECT_FALSE(b.shape.parameters.has("radius"));
  // Wall test by the rotated square's support points: at x = 0.1 its corner (half diagonal
  // 0.1414 at 45 deg, here 0.1 (cos 0.3 + sin 0.3) = 0.125) crosses x = 0.
  EXPECT_THROW(parse_scene(square, "p.json", {"particles.list.0.x=0.12"}), ConfigError);
  EXPECT_NO_THROW(parse_scene(square, "p.json", {"particles.list.0.x=0.13"}));
  // A non-convex list is refused with the polygon's own rule, at the body's path.
  try {
    parse_scene(square, "p.json", {"particles.list.0.vertices=[0, 0, 0.2, 0, 0.05, 0.05, 0, 0.2]"});
    FAIL() << "reflex vertex accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "/particles/list/0");
    EXPECT_NE(std::string(e.what()).find("convex"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene(square, "p.json", {"particles.list.0.vertices=[0, 0, 1, 0]"}),
               ConfigError);  // fewer than 3 vertices (6 numbers)
  // From CSV: the list is one cell of numbers separated by spaces; the two squares overlap.
  const auto dir = std::filesystem::temp_directory_path() / "dlmfd_polygon_csv";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bodies.csv") << "id,shape,x,y,vertices,density\n"
                                    << "0,polygon,0.3,0.3,0 0 0.2 0 0.2 0.2 0 0.2,2\n"
                                    << "1,polygon,0.45,0.3,0 0 0.2 0 0.2 0.2 0 0.2,2\n";
  const std::string from_file = R"({"name": "q", "domain": {"lx": 1, "ly": 1},
    "time": {"end": 1, "dt": 0.01}, "particles": {"mesh_h": 0.02, "file": "bodies.csv"}})";
  try {
    parse_scene(from_file, (dir / "q.json").string());
    FAIL() << "overlapping squares accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps body 0"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bodies.csv") << "id,shape,x,y,vertices,density\n"
                                    << "0,polygon,0.3,0.3,0 0 0.2 0 0.2 0.2 0 0.2,2\n"
                                    << "1,polygon,0.5,0.3,0 0 0.2 0 0.2 0.2 0 0.2,2\n";
  const auto touching = parse_scene(from_file, (dir / "q.json").string());  // faces touch
  ASSERT_EQ(touching.scene.particles->bodies.size(), 2u);
  EXPECT_EQ(touching.scene.particles->bodies[1].shape.parameters.list("vertices")[2], 0.2);
  std::filesystem::remove_all(dir);
}

TEST(SceneConfig, VariableViscosityDefaultsAlphaToOneAndWarnsAboutBeta) {
  const std::string cavity = R"({"name": "c", "domain": {"lx": 1, "ly": 1},
    "time": {"end": 1, "dt": 0.01}, "fluid": {"h": 0.0625, "rheology": "carreau-yasuda",
    "walls": {"top": {"u": 1}}}})";
  const auto c = parse_scene(cavity, "c.json");
  EXPECT_DOUBLE_EQ(c.scene.fluid->alpha, 1.0);
  EXPECT_DOUBLE_EQ(c.scene.fluid->beta, 0.0);
  EXPECT_TRUE(c.warnings.empty());
  const auto w = parse_scene(cavity, "c.json", {"fluid.alpha=0.5", "fluid.beta=0.5"});
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("splitting error"), std::string::npos) << w.warnings[0];
  EXPECT_DOUBLE_EQ(parse_scene(cavity, "c.json", {"fluid.rheology=newtonian"}).scene.fluid->alpha,
                   0.5);  // the seed's shares for a Newtonian fluid without bodies
}

TEST(SceneConfig, Bdf2TimeSchemeTakesTheWholeViscosityAndRefusesOtherShares) {
  const std::string cavity = R"({"name": "c", "domain": {"lx": 1, "ly": 1},
    "time": {"end": 1, "dt": 0.01}, "fluid": {"h": 0.0625, "time_scheme": "bdf2",
    "walls": {"top": {"u": 1}}}})";
  const auto c = parse_scene(cavity, "c.json");
  EXPECT_EQ(c.scene.fluid->time_scheme, "bdf2");
  EXPECT_DOUBLE_EQ(c.scene.fluid->alpha, 1.0);  // its default: one solve, the whole viscosity
  EXPECT_DOUBLE_EQ(c.scene.fluid->beta, 0.0);
  try {
    parse_scene(cavity, "c.json", {"fluid.alpha=0.5", "fluid.beta=0.5"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "/fluid/alpha");
    EXPECT_NE(e.rule().find("bdf2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene(cavity, "c.json", {"fluid.time_scheme=bdf3"}), ConfigError);
}

TEST(SceneConfig, DenseCreepingSuspensionUnderTheTractionCouplingIsWarnedAbout) {
  // A square array of cylinders in creeping flow (one disk in a doubly periodic box, eta = 10,
  // traction share 1): the traction coupling's drag is measured too high from area fraction
  // 0.1 on (docs/validation.md); below, no warning. The auto coupling holds this body (the held
  // coupling, whose drag is the rigid body's): no warning either.
  const auto scene = [](double radius, const char* coupling) {
    return R"({"name": "a", "domain": {"lx": 1, "ly": 1, "periodic": {"x": true, "y": true}},
      "time": {"end": 0.1, "dt": 0.01}, "fluid": {"h": 0.03125, "viscosity": 10},
      "rigidity": {"coupling": ")" +
           std::string(coupling) + R"("},
      "particles": {"mesh_h": 0.03125, "list": [{"x": 0.5, "y": 0.5, "radius": )" +
           std::to_string(radius) + R"(, "density": 1.1}]}})";
  };
  const auto dense = parse_scene(scene(0.26, "traction"), "a.json");  // area fraction 0.21
  ASSERT_EQ(dense.warnings.size(), 1u);
  EXPECT_NE(dense.warnings[0].find("area fraction 0.212"), std::string::npos) << dense.warnings[0];
  EXPECT_NE(dense.warnings[0].find("the held coupling gives the rigid bodies' drag"),
            std::string::npos);
  EXPECT_TRUE(parse_scene(scene(0.1, "traction"), "a.json").warnings.empty());  // 0.031
  EXPECT_TRUE(parse_scene(scene(0.26, "auto"), "a.json").warnings.empty());     // held
  // A body of fewer than 2 cells' radius has too few fluid nodes inside to hold: refused under
  // held, and auto does not hold it (h = 1/32 here, so r = 0.05 is 1.6 cells).
  try {
    parse_scene(scene(0.05, "held"), "a.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "/particles/list/0");
    EXPECT_NE(e.rule().find("equivalent radius of at least 2 h"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(dlm::coupler::holds_free_bodies(parse_scene(scene(0.05, "auto"), "a.json").scene));
  EXPECT_TRUE(dlm::coupler::holds_free_bodies(parse_scene(scene(0.1, "auto"), "a.json").scene));
  // The held coupling balances the hold of Eq. 28 only: beta > 0 is refused.
  try {
    parse_scene(scene(0.26, "held"), "a.json", {"fluid.alpha=0.5", "fluid.beta=0.5"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "/fluid/beta");
    EXPECT_NE(e.rule().find("held coupling"), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, OverrideWithoutEqualsIsRejected) {
  EXPECT_THROW(parse_scene(kDry, "t.json", {"time.dt"}), ConfigError);
}

TEST(SceneConfig, UnknownKeySuggestsTheClosestName) {
  try {
    parse_scene(kDry, "t.json", {"time.dtt=0.1"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "/time/dtt");
    EXPECT_NE(e.rule().find("did you mean 'dt'"), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, BodiesFromCsvFileAreCheckedLikeInlineOnes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "dlmfd_io_csv";
  fs::create_directories(dir);
  std::ofstream(dir / "bodies.csv") << "id,shape,x,y,theta,radius,density\n"
                                       "0,disk,0.3,0.3,0,0.1,1.2\n"
                                       "1,disk,0.7,0.7,0,0.05,2.0\n";
  const std::string scene = R"({"domain": {"lx": 1, "ly": 1}, "time": {"end": 1, "dt": 0.01},
    "particles": {"file": "bodies.csv"}})";
  const auto c = parse_scene(scene, (dir / "s.json").string());
  ASSERT_EQ(c.scene.particles->bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(c.scene.particles->bodies[1].shape.parameters.number("radius"), 0.05);
  EXPECT_DOUBLE_EQ(c.scene.particles->bodies[1].density, 2.0);

  std::ofstream(dir / "bad.csv") << "id,shape,x,y,radius\n0,disk,0.3,0.3,-1\n";
  try {
    parse_scene(R"({"domain": {"lx": 1, "ly": 1}, "time": {"end": 1, "dt": 0.01},
      "particles": {"file": "bad.csv"}})",
                (dir / "s.json").string());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("bad.csv"), std::string::npos);
    EXPECT_EQ(e.path(), "line 2/radius");
  }
  fs::remove_all(dir);
}

TEST(SceneConfig, FluidMeshMustDivideTheDomainEvenly) {
  const std::string fluid = R"({"domain": {"lx": 2, "ly": 8}, "time": {"end": 1, "dt": 0.01},
    "fluid": {"h": 0.0625}})";
  EXPECT_NO_THROW(parse_scene(fluid, "f.json"));                             // 32 x 128 cells
  EXPECT_THROW(parse_scene(fluid, "f.json", {"fluid.h=0.3"}), ConfigError);  // 6.67 cells
  EXPECT_THROW(parse_scene(fluid, "f.json", {"fluid.h=0.6666666666666666"}), ConfigError);  // 3
}

/// The ConfigError path of parse_scene(scene, overrides), or "" if it parses.
std::string error_path(const std::string& scene, std::vector<std::string> overrides = {}) {
  try {
    parse_scene(scene, "p.json", overrides);
  } catch (const ConfigError& e) {
    return e.path();
  }
  return "";
}

TEST(SceneConfig, PeriodicSidesAndTheirRules) {
  // domain.periodic reaches the fluid and the particles; a periodic side takes no wall, needs
  // 6 cells, a body centre in [0, L) and bodies that do not overlap across the seam.
  const std::string scene = R"({"domain": {"lx": 2, "ly": 1, "periodic": {"x": true}},
    "time": {"end": 1, "dt": 0.01},
    "fluid": {"h": 0.0625, "body_force": [2, 0], "walls": {"top": {"u": 1}}},
    "particles": {"mesh_h": 0.0625, "list": [{"x": 1.95, "y": 0.5, "radius": 0.1},
                                             {"x": 0.3, "y": 0.5, "radius": 0.1}]}})";
  const auto c = parse_scene(scene, "p.json");
  EXPECT_TRUE(c.scene.fluid->periodic[0]);
  EXPECT_FALSE(c.scene.fluid->periodic[1]);
  EXPECT_TRUE(c.scene.particles->periodic[0]);
  EXPECT_DOUBLE_EQ(c.scene.fluid->body_force[0], 2.0);
  EXPECT_TRUE(c.scene.balance_weight);  // default: the mixture's weight is balanced
  EXPECT_FALSE(parse_scene(scene, "p.json", {"fluid.balance_weight=false"}).scene.balance_weight);
  // Body 0 crosses the seam at x = 2: allowed along the periodic x, not across the y walls.
  EXPECT_EQ(error_path(scene, {"particles.list.0.y=0.95"}), "/particles/list/0");
  EXPECT_EQ(error_path(scene, {"fluid.walls.left={\"u\": 1}"}), "/fluid/walls/left");
  EXPECT_EQ(error_path(scene, {"domain.periodic.y=true", "fluid.walls.top={\"u\": 1}"}),
            "/fluid/walls/top");
  EXPECT_EQ(error_path(scene, {"particles.list.0.x=2.0"}), "/particles/list/0");   // not in [0, 2)
  EXPECT_EQ(error_path(scene, {"particles.list.1.x=0.02"}), "/particles/list/1");  // overlaps 0
  EXPECT_EQ(error_path(scene, {"particles.list.1.x=0.16"}), "");  // 0.01 apart across the seam
  EXPECT_EQ(error_path(scene, {"domain.lx=0.25", "particles.list.0.x=0.1",
                               "particles.list=[{\"x\": 0.1, \"y\": 0.5, \"radius\": 0.05}]"}),
            "/fluid/h");  // 4 cells along the periodic x
  EXPECT_EQ(error_path(scene, {"domain.lx=0.75", "fluid.h=0.125", "particles.mesh_h=0.125",
                               "particles.list=[{\"x\": 0.4, \"y\": 0.25, \"radius\": 0.2}, "
                               "{\"x\": 0.4, \"y\": 0.75, \"radius\": 0.2}]"}),
            "/domain/periodic/x");  // 0.75 < 4 x 0.2
  EXPECT_EQ(error_path(scene, {"domain.lx=1.0", "fluid.h=0.125", "particles.mesh_h=0.125",
                               "particles.collision.range=0.15",
                               "particles.list=[{\"x\": 0.4, \"y\": 0.25, \"radius\": 0.2}, "
                               "{\"x\": 0.4, \"y\": 0.75, \"radius\": 0.2}]"}),
            "/particles/collision/range");  // 0.4 + 0.15 reaches past 1 / 2
  // One body needs only a period above its diameter (a square array of cylinders).
  EXPECT_EQ(error_path(scene, {"domain.lx=0.75", "fluid.h=0.125", "particles.mesh_h=0.125",
                               "particles.list=[{\"x\": 0.4, \"y\": 0.5, \"radius\": 0.2}]"}),
            "");
  EXPECT_EQ(error_path(scene, {"domain.lx=0.375", "fluid.h=0.0625", "particles.mesh_h=0.0625",
                               "particles.list=[{\"x\": 0.1, \"y\": 0.5, \"radius\": 0.2}]"}),
            "/domain/periodic/x");  // 0.375 < 2 x 0.2
}

TEST(SceneConfig, KeyReferenceInDocsMatchesTheReader) {
  const std::string doc = read_file(std::string(DLMFD_SOURCE_DIR) + "/docs/config.md");
  EXPECT_EQ(doc, dlm::io::config_reference_markdown())
      << "docs/config.md is stale: regenerate it with `build/dlmfd keys > docs/config.md`";
}

TEST(SceneConfig, KeyReferenceListsEveryKeyWithUnitAndDefault) {
  const std::string md = dlm::io::config_reference_markdown();
  EXPECT_NE(md.find("| `/fluid/viscosity` | number | g/(cm s) | 0.01 |"), std::string::npos);
  EXPECT_NE(md.find("| `/particles/list/*/radius` | number | cm | 0.1 |"), std::string::npos);
  EXPECT_NE(md.find("`/particles/collision/model`"), std::string::npos);
}

}  // namespace
