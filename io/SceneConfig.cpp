#include "io/SceneConfig.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string_view>
#include <unordered_map>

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
  r.choice(
      "modulation", w.modulation, wall_modulation_choices(),
      "time dependence of (u, v): constant, ramp min(1, t / period), sine sin(2 pi t / period), "
      "tanh (1 + tanh(8 (t / period - 1/2))) / 2");
  r.number("period", w.period, Range::positive(1e9), "s", "period of the ramp, sine or tanh");
  r.choice(
      "type", w.type,
      {{"velocity", "the velocity above (no-slip when 0)"},
       {"outflow", "open: the do-nothing condition eta du/dn - p n = 0 (u, v, profile unused)"}},
      "kind of side");
  r.finish();
}

/// `shares_default` is called before alpha/beta: it may set their defaults (from the coupling).
void read_fluid(JsonReader r, fluid::FluidOptions& f, bool& balance_weight,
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
  r.choice("time_scheme", f.time_scheme,
           {{"splitting",
             "the seed's first-order Marchuk-Yanenko sub-steps, Eqs. 28-29 (viscosity shares "
             "alpha, beta)"},
            {"bdf2",
             "second order: BDF2 along second-order characteristics, advection and the whole "
             "viscosity in one Stokes solve per step (Boukir et al. 1997; alpha = 1, beta = 0; "
             "first order with bodies or an explicit polymer stress)"}},
           "time discretisation of the fluid");
  shares_default(f);
  r.number("alpha", f.alpha, Range::closed(0.0, 1.0), "",
           "share of the viscosity in the Stokes sub-step (Eq. 28); alpha + beta = 1. Default 1 "
           "with time_scheme bdf2 (its only value), with a viscosity that varies with the flow "
           "(carreau-yasuda, power-law, bingham), "
           "in a scene with a body whose traction share is >= 1/2 (rigidity.coupling; the "
           "traction's drag is consistent only then) or a body of prescribed motion (held in the "
           "viscous sub-steps), or in a scene without bodies at nu dt / h^2 >= 1 (the viscous "
           "solve of Eq. 29 would undo the incompressibility), else the seed's 1/2");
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
  r.vec2("body_force", f.body_force, Range::any(1e7), "cm/s^2",
         "constant body force per unit mass on the whole domain, added to gravity in Eq. 28: "
         "rho_f times it is a mean pressure gradient -dP/dx (drives a periodic channel; bodies "
         "meet it as the pressure force rho_f f V)");
  r.boolean("balance_weight", balance_weight,
            "along a periodic direction with gravity, add the body force that balances the "
            "weight of fluid and free bodies (no net external force: a suspension in an "
            "infinite periodic column); false: the box free-falls and nothing settles");
  JsonReader walls = r.object("walls", "prescribed wall velocities (no-slip when absent)");
  const char* names[4] = {"bottom", "right", "top", "left"};
  for (int s = 0; s < 4; ++s) {
    const bool periodic_side = f.periodic[s % 2 == 0 ? 1 : 0];  // bottom/top: y; right/left: x
    if (periodic_side && walls.has(names[s]))
      throw ConfigError(walls.context().file, walls.path_of(names[s]),
                        std::string("the ") + names[s] + " side is periodic (/domain/periodic/" +
                            (s % 2 == 0 ? "y" : "x") + "): it has no wall to give a velocity");
    read_wall(walls.object(names[s], "velocity of this side (y = 0, x = lx, y = ly, x = 0)"),
              f.walls[s]);
  }
  walls.finish();
  r.finish();
}

void read_body(JsonReader r, particles::ParticleSpec& b) {
  static const std::vector<ModelEntry> shapes = model_entries(particles::shape_registry());
  r.model("shape", b.shape, shapes, "body shape");
  r.number("x", b.x, Range::any(kMaxLength), "cm", "centre, x");
  r.number("y", b.y, Range::any(kMaxLength), "cm", "centre, y");
  r.number("theta", b.theta, Range::any(1e3), "rad", "angle of the body frame (counter-clockwise)");
  r.number("density", b.density, Range::positive(kMaxDensity), "g/cm^3", "body density rho_s");
  r.number("u", b.u, Range::any(1e6), "cm/s", "initial velocity, x (prescribed: for all t)");
  r.number("v", b.v, Range::any(1e6), "cm/s", "initial velocity, y (prescribed: for all t)");
  r.number("omega", b.omega, Range::any(1e6), "rad/s",
           "initial angular velocity (prescribed: for all t)");
  std::string motion = "free";
  r.choice("motion", motion,
           {{"free", "moves under the fluid, gravity and contact forces"},
            {"fixed", "held at rest (u, v, omega must be 0): an obstacle"},
            {"prescribed", "moves at the constant u, v, omega whatever the forces"}},
           "how the body moves; fixed and prescribed bodies are of infinite mass in contacts, "
           "and their hydrodynamic force comes from the rigidity constraint");
  if (motion == "fixed" && (b.u != 0.0 || b.v != 0.0 || b.omega != 0.0))
    r.fail("motion", "a fixed body has u = v = omega = 0 (use \"prescribed\" for a driven one)");
  r.choice("modulation", b.modulation, wall_modulation_choices(),
           "prescribed: time dependence of (u, v, omega): constant, ramp min(1, t / period), sine "
           "sin(2 pi t / period), tanh (1 + tanh(8 (t / period - 1/2))) / 2");
  r.number("period", b.period, Range::positive(1e9), "s",
           "prescribed: period of the ramp, sine or tanh");
  if (b.modulation != "constant" && motion != "prescribed")
    r.fail("modulation", "only a body of \"motion\": \"prescribed\" has a modulated velocity");
  b.motion = motion == "free" ? particles::Motion::free : particles::Motion::prescribed;
  r.finish();
}

/// The keys read_body knows, every shape's parameters included: its own walk in document mode.
std::vector<std::string> body_keys() {
  ReadContext doc{"", true, {}, {}};
  Json resolved = Json::object();
  particles::ParticleSpec b;
  read_body(JsonReader(doc, nullptr, "", &resolved), b);
  std::vector<std::string> keys;
  for (const auto& k : doc.docs) keys.push_back(k.path.substr(1));  // "/radius" -> "radius"
  return keys;
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// The cells of one body file line, trimmed: a cell per comma, plus one (no quoting).
void split_cells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  for (std::size_t at = 0;;) {
    const std::size_t comma = line.find(',', at);
    cells.push_back(trim(line.substr(at, comma == std::string_view::npos ? comma : comma - at)));
    if (comma == std::string_view::npos) return;
    at = comma + 1;
  }
}

/// True if the whole of `s` is one number (a leading '+' allowed), stored in `x`.
bool parse_number(std::string_view s, double& x) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

std::string body_file_path(int line, std::string_view column) {
  return "line " + std::to_string(line) + "/" + std::string(column);
}

/// A body file's header (line 1), checked: it names only read_body's keys and `id`, each once,
/// including x and y, and, if it has no shape column, every parameter of the default shape.
struct BodyFileHeader {
  /// A shape whose rows the file cannot describe: its first parameter without a column.
  struct Gap {
    std::string shape, column, rule;
  };
  std::vector<std::string> columns;
  int id = -1, shape = -1;  ///< index of the id and shape columns, -1 if absent
  int motion = -1;          ///< index of the motion column (text, like shape), -1 if absent
  std::vector<Gap> gaps;

  BodyFileHeader(const std::string& file, const std::vector<std::string_view>& cells)
      : columns(cells.begin(), cells.end()) {
    std::vector<std::string> known = body_keys();
    known.insert(known.begin(), "id");
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::string& c = columns[k];
      if (c.empty())
        throw ConfigError(file, body_file_path(1, "column " + std::to_string(k + 1)),
                          "empty column name");
      if (std::find(columns.begin(), columns.begin() + k, c) != columns.begin() + k)
        throw ConfigError(file, body_file_path(1, c), "column '" + c + "' appears twice");
      if (std::find(known.begin(), known.end(), c) == known.end())
        throw ConfigError(file, body_file_path(1, c), unknown_key_rule(c, known));
    }
    id = index("id");
    shape = index("shape");
    motion = index("motion");
    // A forgotten column would place or size every body by the inline default.
    const std::string rule = "a body file gives each body's x, y and every parameter of its shape";
    for (const char* key : {"x", "y"})
      if (index(key) < 0)
        throw ConfigError(file, body_file_path(1, key),
                          "missing column '" + std::string(key) + "': " + rule);
    for (const auto& e : particles::shape_registry().entries()) {
      std::string first, all;
      for (const auto& p : e.parameters) {
        if (first.empty() && index(p.key) < 0) first = p.key;
        all += (all.empty() ? "" : ", ") + p.key;
      }
      if (!first.empty())
        gaps.push_back(
            {e.name, first,
             "missing column '" + first + "': " + rule + " (" + e.name + ": " + all + ")"});
    }
    if (shape < 0)  // every body has the default shape, as inline
      if (const Gap* g = gap(particles::ParticleSpec{}.shape.name))
        throw ConfigError(file, body_file_path(1, g->column), g->rule);
  }
  int index(const std::string& key) const {
    const auto it = std::find(columns.begin(), columns.end(), key);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
  /// The gap of `shape_name`, or nullptr (none, or an unknown name: read_body lists the valid).
  const Gap* gap(std::string_view shape_name) const {
    for (const auto& g : gaps)
      if (g.shape == shape_name) return &g;
    return nullptr;
  }
};

/// Particles from a CSV body file (`id,shape,x,y,theta,radius,...,density`): every column is a
/// key of read_body, so each row is read and checked exactly like an inline body. A file adds
/// rules, each error naming the file and "line N/column": the header's (BodyFileHeader); a cell
/// per header column in every row; each row's shape has all its parameters as columns; ids, if
/// the file has the column, are unique non-empty labels (the bodies' ids are the row order).
/// Blank lines are skipped.
void read_body_file(JsonReader& r, const std::string& name, const std::string& scene_file,
                    std::vector<particles::ParticleSpec>& bodies) {
  namespace fs = std::filesystem;
  const std::string file = (fs::path(scene_file).parent_path() / name).string();
  std::ifstream in(file, std::ios::binary);
  if (!in) r.fail("file", "cannot read particle file '" + file + "'");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  std::size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // UTF-8 BOM (spreadsheets)
  int line_no = 0;
  std::string_view line;
  const auto next_line = [&] {
    if (pos >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    line = std::string_view(text).substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };
  std::vector<std::string_view> cells;
  if (!next_line()) r.fail("file", "particle file '" + file + "' is empty");
  split_cells(line, cells);
  const BodyFileHeader header(file, cells);
  const auto& cols = header.columns;

  // One row object for all rows, its values overwritten in place (a list cell keeps its
  // array): with JsonReader building no documentation while reading, 100,000 rows read in
  // about 0.15 s instead of 0.6 s (bench/io/bench_body_file).
  Json row = Json::object();
  for (std::size_t k = 0; k < cols.size(); ++k)
    if (static_cast<int>(k) != header.id) row[cols[k]] = nullptr;
  std::vector<Json*> cell_value(cols.size(), nullptr);  // stable: row gets no more keys
  for (std::size_t k = 0; k < cols.size(); ++k)
    if (static_cast<int>(k) != header.id) cell_value[k] = &row[cols[k]];
  Json resolved = Json::object();  // scratch: a file's bodies are not in the resolved scene
  ReadContext ctx{file, false, {}, {}};
  std::unordered_map<std::string, int> id_lines;  // id -> the line it is on
  const auto n_lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  bodies.reserve(bodies.size() + n_lines);
  if (header.id >= 0) id_lines.reserve(n_lines);
  while (next_line()) {
    if (trim(line).empty()) continue;
    split_cells(line, cells);
    const auto at = [&](std::string_view column) { return body_file_path(line_no, column); };
    const auto counts = [&] {
      return std::to_string(cells.size()) + " cells for the " + std::to_string(cols.size()) +
             " header columns";
    };
    if (cells.size() < cols.size())
      throw ConfigError(file, at(cols[cells.size()]), "short row: " + counts());
    if (cells.size() > cols.size())
      throw ConfigError(file, at("column " + std::to_string(cols.size() + 1)),
                        "long row: " + counts());
    if (header.id >= 0) {
      const std::string_view id = cells[header.id];
      if (id.empty())
        throw ConfigError(file, at("id"),
                          "empty id: in a file with an id column every body has a unique label");
      const auto [it, fresh] = id_lines.emplace(id, line_no);
      if (!fresh)
        throw ConfigError(file, at("id"),
                          "id '" + it->first + "' is also on line " + std::to_string(it->second) +
                              ": ids must be unique");
    }
    if (header.shape >= 0)
      if (const auto* g = header.gap(cells[header.shape]))
        throw ConfigError(file, at("shape"), g->rule);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::string_view cell = cells[k];
      if (static_cast<int>(k) == header.id) continue;  // a label; the ids are the row order
      Json& value = *cell_value[k];
      if (static_cast<int>(k) == header.shape || static_cast<int>(k) == header.motion) {
        if (!value.is_string()) value = std::string();
        value.get_ref<std::string&>().assign(cell);
        continue;
      }
      const auto not_a_number = [&](std::string_view item, const std::string& entry) {
        return ConfigError(file, at(cols[k]),
                           item.empty()
                               ? "empty cell: a number is needed"
                               : "'" + std::string(item) + "'" + entry + " is not a number");
      };
      // A list of numbers (polygon vertices) is one cell of numbers separated by spaces.
      if (cell.find_first_of(" \t") != std::string_view::npos) {
        if (!value.is_array()) value = Json::array();
        auto& list = value.get_ref<Json::array_t&>();
        list.clear();
        std::size_t q = 0;
        for (std::size_t from = cell.find_first_not_of(" \t"); from != std::string_view::npos;
             from = cell.find_first_not_of(" \t", from), ++q) {
          const std::string_view item = cell.substr(from, cell.find_first_of(" \t", from) - from);
          double x = 0.0;
          if (!parse_number(item, x))
            throw not_a_number(item, " (entry " + std::to_string(q) + ")");
          list.emplace_back(x);
          from += item.size();
        }
        continue;
      }
      double x = 0.0;
      if (!parse_number(cell, x)) throw not_a_number(cell, "");
      value = x;
    }
    particles::ParticleSpec b;
    read_body(JsonReader(ctx, &row, "line " + std::to_string(line_no), &resolved), b);
    bodies.push_back(std::move(b));
  }
  for (const auto& w : ctx.warnings) r.context().warnings.push_back(file + ": " + w);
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
  r.text("file", file,
         "CSV file of bodies, relative to the scene: a header of list keys, x, y and every "
         "parameter of each body's shape among them, optionally id (unique labels); a cell per "
         "column in every row");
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
  r.integer("checkpoint_every", o.checkpoint_every, 0, 100000000,
            "write checkpoint.h5 at the outputs whose step is a multiple of this (0: at every "
            "output); always at the end and when a run is stopped");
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
  std::array<bool, 2> periodic{false, false};
  JsonReader d = r.object("domain", "the rectangle [0,lx]x[0,ly] bounded by walls");
  d.number("lx", extent[0], Range::positive(kMaxLength), "cm", "width");
  d.number("ly", extent[1], Range::positive(kMaxLength), "cm", "height");
  JsonReader per = d.object("periodic", "periodic directions: opposite sides identified, no walls");
  per.boolean("x", periodic[0],
              "x periodic: the left and right sides are one (bodies cross them; no "
              "fluid.walls.left/right)");
  per.boolean("y", periodic[1],
              "y periodic: the bottom and top sides are one (no fluid.walls.bottom/top)");
  per.finish();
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
  g.number(
      "virtual_mass", s.rigidity.virtual_mass, Range::closed(0.0, 10.0), "",
      "virtual mass alpha rho_f V on both sides of Eq. 30 for bodies lighter than the fluid "
      "(Schwarz et al. 2015; 0: the seed's step, which refuses or loses rho_s / rho_f <= 0.2)");
  g.choice("excess_inertia", s.rigidity.excess_inertia, rigidity_excess_inertia_choices(),
           "the excess inertia (rho_s - rho_f) of Eq. 30: the seed's field form or the body's "
           "rigid motion (coupler/SceneOptions.hpp)");
  g.finish();
  if (r.has("particles")) {
    s.particles.emplace();
    s.particles->lx = extent[0];
    s.particles->ly = extent[1];
    s.particles->periodic = periodic;
    s.particles->gravity = gravity;
    read_particles(r.object("particles", "the rigid bodies (absent: pure fluid)"), *s.particles,
                   c.file, c.bodies_file);
  }
  if (r.has("fluid")) {
    s.fluid.emplace();
    s.fluid->lx = extent[0];
    s.fluid->ly = extent[1];
    s.fluid->periodic = periodic;
    s.fluid->gravity = gravity;
    read_fluid(
        r.object("fluid", "the suspending fluid (absent: particles alone)"), *s.fluid,
        s.balance_weight, [&](fluid::FluidOptions& f) {
          // All of the viscosity in Eq. 28 with the bdf2 scheme (one solve per step), where
          // the traction coupling carries a body
          // (share >= 1/2, coupler/Scene.hpp) or the viscosity varies with the flow (its
          // explicit remainder is in Eq. 28: GeneralizedNewtonianRheology.hpp); the
          // seed's 1/2, 1/2 otherwise.
          bool all_in_eq28 = f.time_scheme == "bdf2" ||
                             fluid::rheology_registry().at(f.rheology.name).info.variable_viscosity;
          if (s.particles) {
            coupler::SceneOptions probe;
            probe.fluid = f;
            probe.particles = s.particles;
            probe.rigidity = s.rigidity;
            const std::vector<double> share = coupler::traction_shares(probe);
            all_in_eq28 = all_in_eq28 ||
                          (!share.empty() && *std::max_element(share.begin(), share.end()) >= 0.5);
            // A body of prescribed motion is held in the viscous sub-steps (Scene.hpp), and a
            // viscous solve of Eq. 29, which does not see the pressure, would hold it alone.
            for (const auto& b : s.particles->bodies)
              all_in_eq28 = all_in_eq28 || b.motion == particles::Motion::prescribed;
          } else {
            // A fluid alone in the viscous regime: the viscous solve of Eq. 29 does not see the
            // pressure, and at nu dt / h^2 >= 1 its share undoes the incompressibility of Eq. 28
            // (creeping cavity: psi_min -2.8 % at 1, -22 % at 10, -86 % at 100 with 1/2, 1/2;
            // docs/validation.md, "Oldroyd-B cavity with the regularised lid").
            all_in_eq28 = all_in_eq28 || fluid::viscous_step_number(f, s.time.dt) >= 1.0;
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
