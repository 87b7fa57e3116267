#include "study/StudyConfig.hpp"

#include "particles/MakeShape.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/ConfigError.hpp"
#include "io/JsonReader.hpp"
#include "io/SceneConfig.hpp"

namespace dlm::study {

using io::Choice;
using io::ConfigError;
using io::format_number;
using io::Json;
using io::JsonReader;
using io::load_scene;
using io::parse_json_object;
using io::Range;
using io::ReadContext;
using io::SceneConfig;

namespace {

namespace fs = std::filesystem;

constexpr double kMaxTime = 1e9;  // s

bool is_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

/// A map of scene key path -> value (`{"fluid.h": 0.03125}`), read from the raw JSON: its keys
/// are scene paths, not study keys. `r` has registered the key and checked it is an object.
void read_override_map(const ReadContext& ctx, const Json* raw, const std::string& path,
                       std::vector<std::pair<std::string, std::string>>& out) {
  if (ctx.document || raw == nullptr) return;
  for (const auto& item : raw->items()) {
    const std::string& key = item.key();
    const std::string p = path + "/" + key;
    bool ok = !key.empty() && key.front() != '.' && key.back() != '.' &&
              key.find("..") == std::string::npos;
    if (!ok)
      throw ConfigError(ctx.file, p,
                        "a scene key path is written like fluid.h or particles.list.0.x");
    if (item.value().is_null()) throw ConfigError(ctx.file, p, "a value is needed, got null");
    out.emplace_back(key, item.value().dump());
  }
}

const Json* child(const Json* node, const char* key) {
  if (node == nullptr || !node->is_object()) return nullptr;
  const auto it = node->find(key);
  return it == node->end() ? nullptr : &*it;
}

const Json* element_of(const Json* node, const char* key, std::size_t i) {
  const Json* a = child(node, key);
  return a && a->is_array() && i < a->size() ? &(*a)[i] : nullptr;
}

const std::vector<Choice>& kind_choices() {
  static const std::vector<Choice> c = {
      {"particle", "a particle quantity (end, at a time, time mean, trajectory)"},
      {"event", "an event time of two bodies (kissing, tumbling)"},
      {"probe", "a line probe of the fluid (profile error, value at a point)"}};
  return c;
}

void read_metric(JsonReader r, const std::vector<Choice>& families, StudyMetric& m) {
  r.text("name", m.name, "column name in study.csv: letters, digits, '_' and '-'");
  r.text("description", m.description, "what the metric measures (tables and plot titles)");
  r.choice("kind", m.kind, kind_choices(), "what is measured");
  r.choice("quantity", m.quantity,
           {{"x", "centre x, cm"},
            {"y", "centre y, cm"},
            {"theta", "angle, rad"},
            {"u", "velocity x, cm/s (particle or probe)"},
            {"v", "velocity y, cm/s (particle or probe)"},
            {"omega", "angular velocity, rad/s"},
            {"speed", "|U|, cm/s"},
            {"position", "trajectory only: |X - X_ref|, cm"},
            {"velocity", "trajectory only: |U - U_ref|, cm/s"},
            {"p", "probe pressure (defined up to a constant)"}},
           "particle or probe quantity");
  r.choice("statistic", m.statistic,
           {{"end", "particle: value at the last output"},
            {"at", "particle: value at time t (linear in time)"},
            {"mean", "particle: time mean over window (trapezoidal rule)"},
            {"trajectory",
             "particle: max over t <= until of |q - q_ref| (reference interpolated "
             "linearly in time)"},
            {"profile", "probe: max or rms difference along the probe at the last output"},
            {"point", "probe: value at the sample nearest point, at the last output"}},
           "how the quantity is reduced to one number (kinds particle and probe)");
  r.choice("event", m.event,
           {{"kissing",
             "first minimum of the surface gap of two disks that is the smallest sample "
             "within +-span (parabolic vertex)"},
            {"drafting", "first time the surface gap of two disks falls below gap (linear in t)"},
            {"tumbling", "first time the line of centres passes horizontal (linear in time)"}},
           "kind event: which event time");
  r.number("span", m.span, Range::non_negative(1e6), "s",
           "event kissing: a minimum counts if no sample within +-span is smaller (0: the first "
           "local minimum; 0.1 s: scripts/dkt_metrics.py at its 0.1 s output cadence)");
  r.number("gap", m.gap, Range::positive(1e4), "cm", "event drafting: the surface gap threshold");
  r.integer("body", m.body, -1, 1000000000, "particle: body index (-1: the largest over bodies)");
  r.integer("other", m.other, 0, 1000000000, "event: the second body (the first is body)");
  r.number("t", m.t, Range::any(kMaxTime), "s", "statistic at: the time");
  r.vec2("window", m.window, Range::any(kMaxTime), "s", "statistic mean: [t0, t1]");
  r.number("until", m.until, Range::any(kMaxTime), "s",
           "statistic trajectory: last time compared (< 0: the end of the run)");
  r.text("probe", m.probe, "kind probe: the probe name (scene key output.probes)");
  r.choice("norm", m.norm,
           {{"max", "largest absolute difference"}, {"rms", "root mean square difference"}},
           "statistic profile: norm along the probe");
  r.vec2("point", m.point, Range::any(1e4), "cm", "statistic point: the sample nearest it");
  std::string reference = "finest";
  r.choice("reference", reference,
           {{"exact",
             "an exact value ('exact', 'exact_polynomial' or 'exact_table'; cite it in "
             "description)"},
            {"finest", "the reference run of the run's own family (default: its last run)"},
            {"reference_run", "the study's reference_run"}},
           "where the reference value comes from");
  m.reference = reference == "exact"    ? StudyReference::exact
                : reference == "finest" ? StudyReference::finest
                                        : StudyReference::reference_run;
  r.number("exact", m.exact, Range::any(1e12), "",
           "reference exact: the exact value of the metric (particle, event, probe point)");
  r.choice("variable", m.variable, {{"x", "probe sample x"}, {"y", "probe sample y"}},
           "exact_polynomial: the variable");
  const std::size_t n = r.array_size("exact_polynomial");
  for (std::size_t i = 0; i < n; ++i) {
    JsonReader e =
        r.element("exact_polynomial", i,
                  "reference exact, statistic profile: terms coefficient x variable^power");
    int power = 0;
    double coefficient = 0.0;
    e.integer("power", power, 0, 64, "exponent");
    e.number("coefficient", coefficient, Range::any(1e12), "", "coefficient");
    e.finish();
    if (!r.context().document) m.polynomial.emplace_back(power, coefficient);
  }
  const std::size_t nt = r.array_size("exact_table");
  for (std::size_t i = 0; i < nt; ++i) {
    JsonReader e = r.element("exact_table", i,
                             "reference exact, statistic profile: a published value of the "
                             "quantity at a point of the variable (the probe interpolated "
                             "linearly there; cite the source in description)");
    double at = 0.0, value = 0.0;
    e.number("at", at, Range::any(1e6), "cm", "the variable's value (x or y)");
    e.number("value", value, Range::any(1e12), "", "the quantity there");
    e.finish();
    if (!r.context().document) m.table.emplace_back(at, value);
  }
  std::string error = "absolute";
  r.choice("error", error,
           {{"absolute", "|value - reference|"},
            {"relative",
             "|value - reference| / |reference| (profiles and trajectories: over the "
             "max or rms of the reference)"}},
           "error measure");
  m.relative = error == "relative";
  r.choice_list("families", m.families, families,
                "the families the metric applies to (default []: all)");
  r.finish();
}

/// The one walk over the study schema; in document mode it lists every key.
void read_study(JsonReader r, const Json* raw, StudyConfig& s,
                std::vector<std::pair<std::string, std::string>>& base,
                std::vector<std::vector<std::vector<std::pair<std::string, std::string>>>>& runs,
                std::vector<std::pair<std::string, std::string>>& reference_run,
                bool& has_reference_run) {
  ReadContext& ctx = r.context();
  r.text("name", s.name, "study name (default: the file name without extension)");
  r.text("description", s.description,
         "what the study measures; cite the source of every exact value here");
  r.text("scene", s.scene_file, "the scene file, relative to the study file (required)");
  r.integer("threads", s.threads, 1, 256,
            "OpenMP threads of each run (--jobs default: cores / this)");
  {
    JsonReader set = r.object("set", "base overrides of every run: {\"scene.key.path\": value}");
    (void)set;  // its keys are scene paths, read below from the raw JSON
    read_override_map(ctx, child(raw, "set"), "/set", base);
  }
  const std::size_t nf = r.array_size("families");
  if (nf == 0 && !ctx.document) r.fail("families", "a study needs at least one family");
  for (std::size_t f = 0; f < nf; ++f) {
    JsonReader fam = r.element("families", f, "the option families (required, at least one)");
    const Json* fraw = element_of(raw, "families", f);
    StudyFamily family;
    fam.text("name", family.name, "family name: letters, digits, '_' and '-' (required)");
    fam.text("parameter", family.parameter,
             "scene key path of the varied parameter, the abscissa p of the observed order "
             "(\"\": no order)");
    fam.boolean("inverse", family.inverse, "p = 1 / value (for options where larger is finer, K)");
    int reference = -1;
    fam.integer("reference", reference, -1, 1000000,
                "index of the family's reference run for 'finest' metrics (-1: the last)");
    std::vector<std::vector<std::pair<std::string, std::string>>> family_runs;
    const std::size_t nr = fam.array_size("runs");
    if (nr == 0 && !ctx.document) fam.fail("runs", "a family needs at least one run");
    for (std::size_t k = 0; k < nr; ++k) {
      JsonReader run =
          fam.element("runs", k, "the runs: each {\"scene.key.path\": value, ...} (required)");
      (void)run;
      family_runs.emplace_back();
      read_override_map(ctx, element_of(fraw, "runs", k),
                        "/families/" + std::to_string(f) + "/runs/" + std::to_string(k),
                        family_runs.back());
    }
    fam.finish();
    if (ctx.document) continue;
    const std::string fp = "/families/" + std::to_string(f);
    if (!is_name(family.name))
      throw ConfigError(ctx.file, fp + "/name",
                        "must be non-empty letters, digits, '_' or '-' (it names run folders)");
    for (const auto& other : s.families)
      if (other.name == family.name)
        throw ConfigError(ctx.file, fp + "/name", "'" + family.name + "' is used twice");
    if (reference >= static_cast<int>(nr))
      throw ConfigError(ctx.file, fp + "/reference",
                        "must be a run index below " + std::to_string(nr) + " (or -1: the last)");
    family.reference = reference < 0 ? nr - 1 : static_cast<std::size_t>(reference);
    s.families.push_back(family);
    runs.push_back(family_runs);
  }
  has_reference_run = r.has("reference_run") && !ctx.document;
  {
    JsonReader ref = r.object("reference_run",
                              "overrides of a separate reference run (run as "
                              "'reference-0') for metrics with reference 'reference_run'");
    (void)ref;
    read_override_map(ctx, child(raw, "reference_run"), "/reference_run", reference_run);
  }
  std::vector<Choice> family_choices;
  for (const auto& f : s.families) family_choices.push_back({f.name, ""});
  if (ctx.document) family_choices.push_back({"<family name>", ""});
  const std::size_t nm = r.array_size("metrics");
  if (nm == 0 && !ctx.document) r.fail("metrics", "a study needs at least one metric");
  for (std::size_t i = 0; i < nm; ++i) {
    StudyMetric m;
    read_metric(r.element("metrics", i, "the error metrics (required, at least one)"),
                family_choices, m);
    if (!ctx.document) s.metrics.push_back(m);
  }
  r.finish();
}

std::string key_to_pointer(const std::string& key_path) {
  std::string pointer;
  std::stringstream ss(key_path);
  std::string part;
  while (std::getline(ss, part, '.')) pointer += "/" + part;
  return pointer;
}

/// Checks one metric against one run's scene; `mp` is the metric's JSON path.
void check_metric_on_run(const StudyConfig& s, const StudyMetric& m, const std::string& mp,
                         const SceneConfig& c, const std::string& run_id) {
  const std::string where = " (run " + run_id + ")";
  const double end = c.scene.time.end;
  auto need_time = [&](double t, const std::string& key) {
    if (t > end + 1e-12)
      throw ConfigError(s.file, mp + "/" + key,
                        format_number(t) + " s is after the end of run " + run_id + " (" +
                            format_number(end) + " s)");
  };
  if (m.kind == "particle" || m.kind == "event") {
    if (!c.scene.particles)
      throw ConfigError(s.file, mp + "/kind", "the scene has no particles" + where);
    const int n = static_cast<int>(c.scene.particles->bodies.size());
    if (m.body >= n)
      throw ConfigError(s.file, mp + "/body",
                        "body " + std::to_string(m.body) + " does not exist; the scene has " +
                            std::to_string(n) + where);
    if (m.kind == "event") {
      if (m.other >= n || m.other == m.body || m.body < 0)
        throw ConfigError(s.file, mp + "/other",
                          "an event needs two different bodies below " + std::to_string(n));
      if (m.event == "kissing" || m.event == "drafting")
        for (int b : {m.body, m.other})
          if (c.scene.particles->bodies[static_cast<std::size_t>(b)].shape.name != "disk")
            throw ConfigError(s.file, mp + "/event",
                              "kissing is defined for disks (surface gap = distance - radii); "
                              "body " +
                                  std::to_string(b) + " is not a disk" + where);
    }
    if (m.statistic == "at") need_time(m.t, "t");
    if (m.statistic == "mean") need_time(m.window[1], "window/1");
    if (m.statistic == "trajectory" && m.until >= 0.0) need_time(m.until, "until");
  } else {
    if (!c.scene.fluid) throw ConfigError(s.file, mp + "/kind", "the scene has no fluid" + where);
    const auto& pr = c.output.probes;
    if (std::none_of(pr.begin(), pr.end(), [&](const auto& p) { return p.name == m.probe; }))
      throw ConfigError(s.file, mp + "/probe",
                        "no probe named '" + m.probe + "' in output.probes" + where);
  }
}

/// Rules of one metric that involve more than one key.
void check_metric(const StudyConfig& s, const StudyMetric& m, const std::string& mp) {
  auto fail = [&](const std::string& key, const std::string& rule) {
    throw ConfigError(s.file, mp + (key.empty() ? "" : "/" + key), rule);
  };
  if (!is_name(m.name)) fail("name", "must be non-empty letters, digits, '_' or '-'");
  if (m.kind.empty()) fail("kind", "is required: particle, event or probe");
  if (m.kind != "event" && m.quantity.empty()) fail("quantity", "is required for kind " + m.kind);
  if (m.kind != "event" && m.statistic.empty()) fail("statistic", "is required for kind " + m.kind);
  if (m.kind == "event" && m.event.empty())
    fail("event", "is required: kissing, drafting or tumbling");
  if (m.kind == "event" && m.event == "drafting" && !(m.gap > 0.0))
    fail("gap", "event drafting needs the gap threshold (cm)");
  const bool particle_stat = m.statistic == "end" || m.statistic == "at" || m.statistic == "mean" ||
                             m.statistic == "trajectory";
  const bool probe_stat = m.statistic == "profile" || m.statistic == "point";
  if (m.kind == "particle") {
    if (!particle_stat) fail("statistic", "kind particle needs end, at, mean or trajectory");
    if (m.quantity == "p") fail("quantity", "p is a probe quantity");
    if ((m.quantity == "position" || m.quantity == "velocity") && m.statistic != "trajectory")
      fail("quantity", "position and velocity (vector differences) need statistic trajectory");
    if (m.body < 0 && m.statistic != "trajectory")
      fail("body", "body -1 (every body) needs statistic trajectory");
    if (m.statistic == "mean" && !(m.window[1] > m.window[0]))
      fail("window", "t1 must be after t0");
    if (m.statistic == "trajectory" && m.reference == StudyReference::exact)
      fail("reference", "a trajectory is compared with a run (finest or reference_run)");
  } else if (m.kind == "event") {
    if (m.body < 0) fail("body", "an event needs a body index >= 0");
  } else {
    if (!probe_stat) fail("statistic", "kind probe needs profile or point");
    if (m.quantity != "u" && m.quantity != "v" && m.quantity != "p")
      fail("quantity", "a probe has u, v and p");
    if (m.probe.empty()) fail("probe", "kind probe needs the probe name");
  }
  if (m.reference == StudyReference::exact) {
    if (m.kind == "probe" && m.statistic == "profile") {
      if (m.polynomial.empty() == m.table.empty())
        fail("exact_polynomial",
             "reference exact of a profile needs the exact polynomial or the exact table (one)");
    } else if (std::isnan(m.exact)) {
      fail("exact", "reference exact needs the exact value");
    } else if (m.relative && m.exact == 0.0) {
      fail("error", "a relative error needs a nonzero exact value");
    }
  }
  if (m.reference == StudyReference::reference_run && !s.reference_run)
    fail("reference", "the study has no reference_run");
}

}  // namespace

bool StudyMetric::applies_to(const std::string& family) const {
  return families.empty() || std::find(families.begin(), families.end(), family) != families.end();
}

std::string StudyMetric::reference_text() const {
  switch (reference) {
    case StudyReference::exact:
      return "exact";
    case StudyReference::finest:
      return "finest run of each family";
    case StudyReference::reference_run:
      return "reference run";
  }
  return "";
}

std::string scene_value(const std::string& resolved_json, const std::string& key_path) {
  const Json j = Json::parse(resolved_json);
  const Json::json_pointer p(key_to_pointer(key_path));
  if (!j.contains(p)) return "";
  return j.at(p).dump();
}

StudyConfig load_study(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(file, "", "no such file");
  if (fs::is_directory(file, ec)) throw ConfigError(file, "", "is a folder, not a study file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, "", "cannot be read (permissions?)");
  std::stringstream ss;
  ss << in.rdbuf();

  StudyConfig s;
  s.file = file;
  s.text = ss.str();
  s.name = fs::path(file).stem().string();
  const Json root = parse_json_object(s.text, file, "a study");
  ReadContext ctx{file, false, {}, {}};
  Json resolved = Json::object();
  std::vector<std::pair<std::string, std::string>> base, reference_overrides;
  std::vector<std::vector<std::vector<std::pair<std::string, std::string>>>> runs;
  bool has_reference_run = false;
  read_study(JsonReader(ctx, &root, "", &resolved), &root, s, base, runs, reference_overrides,
             has_reference_run);

  if (!is_name(s.name))
    throw ConfigError(file, "/name", "must be non-empty letters, digits, '_' or '-'");
  if (s.scene_file.empty()) throw ConfigError(file, "/scene", "a study needs its scene file");
  const fs::path scene = fs::path(s.scene_file).is_absolute()
                             ? fs::path(s.scene_file)
                             : fs::path(file).parent_path() / s.scene_file;
  s.scene_file = scene.lexically_normal().string();
  if (!fs::is_regular_file(scene, ec))
    throw ConfigError(file, "/scene", "no scene file '" + s.scene_file + "'");
  if (has_reference_run)
    for (const auto& f : s.families)
      if (f.name == "reference")
        throw ConfigError(file, "/families", "'reference' names the study's reference_run");

  // Every run's scene, loaded and checked exactly as `dlmfd run` will.
  std::vector<SceneConfig> scenes;
  auto add_run = [&](const std::string& family, int k,
                     const std::vector<std::pair<std::string, std::string>>& own,
                     const std::string& path) {
    StudyRun run;
    run.family = family;
    run.index = k;
    run.id = family + "-" + std::to_string(k);
    run.own = own;
    for (const auto& [key, value] : base) run.overrides.push_back(key + "=" + value);
    for (const auto& [key, value] : own) run.overrides.push_back(key + "=" + value);
    try {
      scenes.push_back(load_scene(s.scene_file, run.overrides));
    } catch (const ConfigError& e) {
      throw ConfigError(file, path,
                        std::string("the scene of run ") + run.id + " is refused: " + e.what());
    }
    run.resolved_json = scenes.back().resolved_json;
    if (scenes.back().scene.particles)
      for (const auto& b : scenes.back().scene.particles->bodies)
        run.radii.push_back(particles::make_shape(b)->bounding_radius());
    s.runs.push_back(run);
    return s.runs.size() - 1;
  };
  for (std::size_t f = 0; f < s.families.size(); ++f) {
    auto& fam = s.families[f];
    const std::string fp = "/families/" + std::to_string(f);
    for (std::size_t k = 0; k < runs[f].size(); ++k) {
      const std::size_t i =
          add_run(fam.name, static_cast<int>(k), runs[f][k], fp + "/runs/" + std::to_string(k));
      fam.runs.push_back(i);
      if (fam.parameter.empty()) continue;
      const std::string v = scene_value(s.runs[i].resolved_json, fam.parameter);
      const Json j = v.empty() ? Json() : Json::parse(v);
      if (!j.is_number() || !(j.get<double>() > 0.0))
        throw ConfigError(file, fp + "/parameter",
                          "'" + fam.parameter +
                              "' must name a positive number of the resolved "
                              "scene (run " +
                              s.runs[i].id + ": " + (v.empty() ? "absent" : v) + ")");
      s.runs[i].abscissa = fam.inverse ? 1.0 / j.get<double>() : j.get<double>();
    }
    fam.reference = fam.runs[fam.reference];
  }
  if (has_reference_run)
    s.reference_run = add_run("reference", 0, reference_overrides, "/reference_run");

  for (std::size_t i = 0; i < s.metrics.size(); ++i) {
    auto& m = s.metrics[i];
    const std::string mp = "/metrics/" + std::to_string(i);
    for (std::size_t k = 0; k < i; ++k)
      if (s.metrics[k].name == m.name)
        throw ConfigError(file, mp + "/name", "'" + m.name + "' is used twice");
    check_metric(s, m, mp);
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
      const bool is_ref = s.reference_run && r == *s.reference_run;
      const bool used =
          is_ref ? m.reference == StudyReference::reference_run : m.applies_to(s.runs[r].family);
      if (used) check_metric_on_run(s, m, mp, scenes[r], s.runs[r].id);
    }
  }
  return s;
}

std::string study_reference_markdown() {
  StudyConfig s;
  ReadContext ctx{"(reference)", true, {}, {}};
  Json resolved = Json::object();
  std::vector<std::pair<std::string, std::string>> base, ref;
  std::vector<std::vector<std::vector<std::pair<std::string, std::string>>>> runs;
  bool has_ref = false;
  read_study(JsonReader(ctx, nullptr, "", &resolved), nullptr, s, base, runs, ref, has_ref);
  std::string md =
      "| key | type | unit | default | allowed | meaning |\n"
      "|---|---|---|---|---|---|\n";
  auto cell = [](std::string x) {
    for (std::size_t i = 0; (i = x.find('|', i)) != std::string::npos; i += 2)
      x.replace(i, 1, "\\|");
    return x;
  };
  for (const auto& k : ctx.docs) {
    md += "| `" + k.path + "` | " + k.type + " | " + k.unit + " | " + cell(k.default_value) +
          " | " + cell(k.rule) + " | " + cell(k.doc) + " |\n";
  }
  return md;
}

}  // namespace dlm::study
