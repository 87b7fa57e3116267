#include "io/SceneConfig.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "coupler/Scene.hpp"
#include "fluid/Rheology.hpp"
#include "fluid/VelocityBlockSolver.hpp"
#include "io/ConfigError.hpp"
#include "io/JsonReader.hpp"
#include "io/ModelCatalog.hpp"
#include "io/SceneRules.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/MakeShape.hpp"
#include "particles/ParticleIntegrator.hpp"

namespace dlm::io {

namespace {

constexpr double kMaxLength = 1e4;     // cm: larger domains/sizes are rejected as absurd
constexpr double kMaxDensity = 1e5;    // g/cm^3
constexpr double kMaxViscosity = 1e6;  // g/(cm s)

void read_wall(JsonReader r, fluid::WallVelocity& w) {
  r.number("u", w.u, Range::any(1e6), "cm/s", "tangential/normal wall velocity, x component");
  r.number("v", w.v, Range::any(1e6), "cm/s", "wall velocity, y component");
  r.choice("profile", w.profile, wall_profile_choices(),
           "velocity profile along the side (u_Gamma of Eq. 4)");
  r.finish();
}

/// `shares_default` is called before alpha/beta: it may set their defaults (from the coupling).
void read_fluid(JsonReader r, fluid::FluidOptions& f,
                const std::function<void(fluid::FluidOptions&)>& shares_default) {
  r.number("h", f.h, Range::positive(kMaxLength), "cm",
           "velocity mesh size; lx/h and ly/h must be even integers (pressure mesh is 2h)");
  r.number("density", f.density, Range::positive(kMaxDensity), "g/cm^3", "fluid density rho_f");
  r.number("viscosity", f.viscosity, Range::positive(kMaxViscosity), "g/(cm s)",
           "dynamic viscosity eta (total viscosity for viscoelastic models)");
  r.model("rheology", f.rheology, model_entries(fluid::rheology_registry()),
          "constitutive model of the fluid");
  r.choice("advection", f.advection, advection_choices(),
           "method of the advection sub-step (Eq. 29)");
  shares_default(f);
  r.number("alpha", f.alpha, Range::closed(0.0, 1.0), "",
           "share of the viscosity in the Stokes sub-step (Eq. 28); alpha + beta = 1. Default 1 "
           "with a viscosity that varies with the flow (carreau-yasuda) or "
           "in a scene with a body whose traction share is >= 1/2 (rigidity.coupling; the "
           "traction's drag is consistent only then), else the seed's 1/2");
  r.number("beta", f.beta, Range::closed(0.0, 1.0), "",
           "share of the viscosity in the advection sub-step (Eq. 29); alpha + beta = 1. Default "
           "0 where alpha defaults to 1 (its viscous solve does not see the pressure), else 1/2");
  r.number("solver_tol", f.solver_tol, Range::open_closed(0.0, 1e-2), "",
           "relative tolerance of the iterative fluid solvers");
  r.integer("max_iterations", f.max_iterations, 1, 100000,
            "Uzawa-CG iteration limit of the Stokes sub-step (Eq. 28)");
  r.number("max_speed", f.max_speed, Range::positive(1e12), "cm/s",
           "a nodal speed above this is reported as divergence (exit 3)");
  r.model("velocity_solver", f.velocity_solver, model_entries(fluid::velocity_solver_registry()),
          "solver of the velocity blocks of Eqs. 28 and 29");
  r.integer("threads", f.n_threads, 0, 256, "OpenMP threads for fluid kernels (0: all cores)");
  JsonReader walls = r.object("walls", "prescribed wall velocities (no-slip when absent)");
  const char* names[4] = {"bottom", "right", "top", "left"};
  for (int s = 0; s < 4; ++s)
    read_wall(walls.object(names[s], "velocity of this side (y = 0, x = lx, y = ly, x = 0)"),
              f.walls[s]);
  walls.finish();
  r.finish();
}

void read_body(JsonReader r, particles::ParticleSpec& b) {
  r.model("shape", b.shape, model_entries(particles::shape_registry()), "body shape");
  r.number("x", b.x, Range::any(kMaxLength), "cm", "centre, x");
  r.number("y", b.y, Range::any(kMaxLength), "cm", "centre, y");
  r.number("theta", b.theta, Range::any(1e3), "rad", "angle of the body frame (counter-clockwise)");
  r.number("density", b.density, Range::positive(kMaxDensity), "g/cm^3", "body density rho_s");
  r.number("u", b.u, Range::any(1e6), "cm/s", "initial velocity, x");
  r.number("v", b.v, Range::any(1e6), "cm/s", "initial velocity, y");
  r.number("omega", b.omega, Range::any(1e6), "rad/s", "initial angular velocity");
  r.finish();
}

/// Particles from a CSV file (`id,shape,x,y,theta,radius,...,density`): every column is a key
/// of a list element, so each row is read and checked exactly like an inline body.
void read_body_file(JsonReader& r, const std::string& name, const std::string& scene_file,
                    std::vector<particles::ParticleSpec>& bodies) {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(scene_file).parent_path() / name;
  std::ifstream in(p);
  if (!in) r.fail("file", "cannot read particle file '" + p.string() + "'");
  std::string line;
  if (!std::getline(in, line)) r.fail("file", "particle file '" + p.string() + "' is empty");
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c.substr(0, c.find_last_not_of(" \r") + 1));
  }
  ReadContext ctx{p.string(), false, {}, {}};
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string cell;
    Json row = Json::object();
    for (std::size_t k = 0; std::getline(ss, cell, ','); ++k) {
      cell = cell.substr(0, cell.find_last_not_of(" \r") + 1);
      if (k >= cols.size())
        throw ConfigError(p.string(), "line " + std::to_string(line_no),
                          "more cells than header columns");
      if (cols[k] == "id") continue;  // ids are the row order; the column is for humans
      if (cols[k] == "shape") {
        row[cols[k]] = cell;
        continue;
      }
      // A list of numbers (polygon vertices) is one cell of numbers separated by spaces.
      std::stringstream words(cell);
      std::vector<std::string> items;
      for (std::string w; words >> w;) items.push_back(w);
      if (items.size() > 1) {
        Json list = Json::array();
        for (std::size_t q = 0; q < items.size(); ++q) {
          std::size_t used_q = 0;
          double xq = 0.0;
          try {
            xq = std::stod(items[q], &used_q);
          } catch (const std::exception&) {
            used_q = 0;
          }
          if (used_q == 0 || used_q != items[q].size())
            throw ConfigError(
                p.string(), "line " + std::to_string(line_no) + "/" + cols[k],
                "'" + items[q] + "' (entry " + std::to_string(q) + ") is not a number");
          list.push_back(xq);
        }
        row[cols[k]] = list;
        continue;
      }
      double x = 0.0;
      std::size_t used = 0;
      try {
        x = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.size())
        throw ConfigError(p.string(), "line " + std::to_string(line_no) + "/" + cols[k],
                          "'" + cell + "' is not a number");
      row[cols[k]] = x;
    }
    Json resolved = Json::object();
    particles::ParticleSpec b;
    read_body(JsonReader(ctx, &row, "line " + std::to_string(line_no), &resolved), b);
    bodies.push_back(b);
  }
  for (const auto& w : ctx.warnings) r.context().warnings.push_back(p.string() + ": " + w);
}

void read_particles(JsonReader r, particles::ParticleOptions& p, const std::string& scene_file,
                    std::string& bodies_file) {
  r.number("mesh_h", p.mesh_h, Range::positive(kMaxLength), "cm",
           "particle (Lagrange multiplier) mesh size h_p; must be >= the fluid h");
  const std::size_t n = r.array_size("list");
  for (std::size_t i = 0; i < n; ++i) {
    particles::ParticleSpec b;
    read_body(r.element("list", i, "the bodies, inline (ids are the list order)"), b);
    if (!r.context().document) p.bodies.push_back(b);
  }
  std::string file;
  r.text("file", file, "CSV file of bodies, relative to the scene (header: the list keys)");
  if (!file.empty()) {
    if (n > 0) r.fail("file", "give the bodies either inline in 'list' or in 'file', not both");
    read_body_file(r, file, scene_file, p.bodies);
    bodies_file = file;
  }
  if (!r.context().document && p.bodies.empty())
    r.fail("list", "a particles section needs at least one body (in 'list' or 'file')");

  JsonReader c = r.object("collision", "collision model (Glowinski et al. 1999 by default)");
  c.model("model", p.collision, model_entries(particles::collision_registry()), "collision model");
  c.finish();

  JsonReader g = r.object("integrator", "particle position integrator (Eqs. 25-27)");
  auto& io = p.integrator;
  g.model("model", io.model, model_entries(particles::integrator_registry()),
          "particle integrator");
  g.number("max_penetration", io.max_penetration, Range::positive(10.0), "",
           "failure bound: a gap below -this x the smaller bounding radius stops the run (exit 3)");
  g.number("max_energy_growth", io.max_energy_growth, Range::any(1e6), "",
           "energy guard (exit 3): dry runs, kinetic + gravity potential energy above (1 + this) x "
           "initial; with a fluid, fluid + body kinetic + buoyant potential energy above (1 + "
           "this) x (initial + box at the fastest wall speed) (< 0: off)");
  g.finish();
  r.finish();
}

void read_output(JsonReader r, OutputOptions& o, bool has_fluid) {
  if (!has_fluid) o.fields.clear();  // a dry scene has no fields to write
  r.text("dir", o.dir, "output folder (empty: runs/<name>); --out overrides");
  r.integer("every", o.every, 1, 100000000, "write output every this many time steps");
  r.choice_list("fields", o.fields, field_choices(),
                "fields written to fields.h5 (default without a fluid: none)");
  const std::size_t n = r.array_size("probes");
  for (std::size_t i = 0; i < n; ++i) {
    JsonReader e = r.element("probes", i, "line probes written to probes/<name>.csv");
    ProbeOptions pr;
    e.text("name", pr.name, "probe name: letters, digits, '_' and '-' (the CSV file name)");
    e.vec2("from", pr.from, Range::any(kMaxLength), "cm", "first sample point");
    e.vec2("to", pr.to, Range::any(kMaxLength), "cm", "last sample point");
    e.integer("n", pr.n, 2, 1000000, "number of sample points");
    e.finish();
    if (!r.context().document) o.probes.push_back(pr);
  }
  r.finish();
}

/// Applies `a.b.c=value` to the raw JSON. The value is parsed as JSON, else taken as a string.
void apply_override(Json& root, const std::string& file, const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(file, "--set " + item, "an override is written key.path=value");
  std::string pointer;
  std::stringstream ss(item.substr(0, eq));
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) throw ConfigError(file, "--set " + item, "empty key in the path");
    pointer += "/" + part;
  }
  const std::string text = item.substr(eq + 1);
  Json value = Json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;
  try {
    root[Json::json_pointer(pointer)] = value;
  } catch (const std::exception& e) {
    throw ConfigError(file, pointer, std::string("--set cannot apply here: ") + e.what());
  }
}

/// The one walk over the scene schema; in document mode it lists every key.
void read_scene(JsonReader r, SceneConfig& c) {
  auto& s = c.scene;
  r.text("name", s.name,
         "scene name (default: the scene file name without extension); output goes to runs/<name>");
  r.text("description", c.description, "free text about the scene (kept in run.json)");
  std::array<double, 2> gravity{0.0, -981.0};
  r.vec2("gravity", gravity, Range::any(1e7), "cm/s^2", "gravitational acceleration g");
  std::array<double, 2> extent{2.0, 8.0};
  JsonReader d = r.object("domain", "the rectangle [0,lx]x[0,ly] bounded by walls");
  d.number("lx", extent[0], Range::positive(kMaxLength), "cm", "width");
  d.number("ly", extent[1], Range::positive(kMaxLength), "cm", "height");
  d.finish();
  JsonReader t = r.object("time", "time window and step");
  t.number("start", s.time.start, Range::any(1e9), "s", "start time");
  t.number("end", s.time.end, Range::any(1e9), "s", "end time (> start)");
  t.number("dt", s.time.dt, Range::positive(1e6), "s", "time step");
  t.finish();
  JsonReader g = r.object("rigidity", "rigidity sub-step (Eq. 30): solver and coupling");
  g.choice("solver", s.rigidity.solver, rigidity_choices(), "rigidity solver");
  g.choice("coupling", s.rigidity.coupling, rigidity_coupling_choices(),
           "how the rigidity step meets the viscous sub-steps (coupler/Scene.hpp; "
           "docs/validation.md, viscous regime)");
  g.number("tol", s.rigidity.tol, Range::open_closed(0.0, 1e-2), "", "relative tolerance");
  g.integer("max_iter", s.rigidity.max_iter, 1, 1000000, "iteration cap");
  g.finish();
  if (r.has("particles")) {
    s.particles.emplace();
    s.particles->lx = extent[0];
    s.particles->ly = extent[1];
    s.particles->gravity = gravity;
    read_particles(r.object("particles", "the rigid bodies (absent: pure fluid)"), *s.particles,
                   c.file, c.bodies_file);
  }
  if (r.has("fluid")) {
    s.fluid.emplace();
    s.fluid->lx = extent[0];
    s.fluid->ly = extent[1];
    s.fluid->gravity = gravity;
    read_fluid(
        r.object("fluid", "the suspending fluid (absent: particles alone)"), *s.fluid,
        [&](fluid::FluidOptions& f) {
          // All of the viscosity in Eq. 28 where the traction coupling carries a body
          // (share >= 1/2, coupler/Scene.hpp) or the viscosity varies with the flow (its
          // explicit remainder is in Eq. 28: GeneralizedNewtonianRheology.hpp); the
          // seed's 1/2, 1/2 otherwise.
          bool all_in_eq28 = fluid::rheology_registry().at(f.rheology.name).info.variable_viscosity;
          if (s.particles) {
            coupler::SceneOptions probe;
            probe.fluid = f;
            probe.particles = s.particles;
            probe.rigidity = s.rigidity;
            const std::vector<double> share = coupler::traction_shares(probe);
            all_in_eq28 = all_in_eq28 ||
                          (!share.empty() && *std::max_element(share.begin(), share.end()) >= 0.5);
          }
          if (all_in_eq28) {
            f.alpha = 1.0;
            f.beta = 0.0;
          }
        });
  }
  read_output(r.object("output", "what is written and how often"), c.output, s.fluid.has_value());
  r.finish();
}

}  // namespace

SceneConfig parse_scene(const std::string& text, const std::string& file,
                        const std::vector<std::string>& overrides) {
  Json root = parse_json_object(text, file, "a scene");
  for (const auto& o : overrides) apply_override(root, file, o);
  SceneConfig c;
  c.file = file;
  c.scene.name = std::filesystem::path(file).stem().string();
  ReadContext ctx{file, false, {}, {}};
  Json resolved = Json::object();
  read_scene(JsonReader(ctx, &root, "", &resolved), c);
  c.warnings = ctx.warnings;
  check_scene_rules(c);
  c.resolved_json = resolved.dump(2);
  return c;
}

SceneConfig load_scene(const std::string& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw ConfigError(file, "", "no such file");
  if (std::filesystem::is_directory(file, ec))
    throw ConfigError(file, "", "is a folder, not a scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, "", "cannot be read (permissions?)");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(file, "", "read error");
  return parse_scene(ss.str(), file, overrides);
}

std::string config_reference_markdown() {
  SceneConfig c;
  c.scene.name = "<file name>";
  ReadContext ctx{"(reference)", true, {}, {}};
  Json resolved = Json::object();
  read_scene(JsonReader(ctx, nullptr, "", &resolved), c);
  std::string md =
      "# Scene keys\n\n"
      "Generated by `dlmfd keys` from the reader itself (a test checks this page against it).\n"
      "Units are CGS (cm, g, s). Paths are JSON pointers; `*` is any element of an array.\n"
      "A scene needs `fluid`, `particles` or both: without `fluid` the particles run alone\n"
      "(dry granular dynamics), without `particles` the fluid runs alone.\n\n"
      "| key | type | unit | default | allowed | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& k : ctx.docs) {
    auto cell = [](std::string s) {
      for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2)
        s.replace(i, 1, "\\|");
      return s;
    };
    md += "| `" + k.path + "` | " + k.type + " | " + k.unit + " | " + cell(k.default_value) +
          " | " + cell(k.rule) + " | " + cell(k.doc) + " |\n";
  }
  return md;
}

}  // namespace dlm::io
