#pragma once
/// \file StudyConfig.hpp
/// STUDY.json for `dlmfd study`: one scene, base overrides, option families (each a named list
/// of runs, each run a map of scene key path -> value) and the error metrics with the source of
/// their reference (exact value, the finest run of each family, or a designated reference run).
/// Read by the same schema-driven JsonReader as scenes, so bad input names the JSON path and the
/// rule (exit code 2) and unknown keys suggest the closest name; every run's scene is loaded and
/// checked, and every metric is checked against every run's scene, before anything is written.
/// The key reference is `study_reference_markdown()` (`dlmfd study --keys`, docs/studies.md).

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dlm::study {

/// One run of the ladder.
struct StudyRun {
  std::string id;      ///< "<family>-<k>": its folder under DIR/runs/
  std::string family;  ///< family name ("reference" for the study's reference run)
  int index = 0;       ///< k, the position in the family
  /// `--set` arguments of the child run: the study's base `set`, then the run's own (later wins).
  std::vector<std::string> overrides;
  /// The run's own overrides (key path, value as JSON text), for the CSV and the Markdown table.
  std::vector<std::pair<std::string, std::string>> own;
  std::string resolved_json;  ///< the run's resolved scene (what `dlmfd check` prints)
  std::vector<double>
      radii;  ///< bounding radius of each body, cm (disk radius; ellipse semi_major)
  double abscissa = std::numeric_limits<double>::quiet_NaN();  ///< p of the order fit, or NaN
};

/// A named list of runs varying one option; the observed order is fitted against `parameter`.
struct StudyFamily {
  std::string name;
  std::string parameter;          ///< scene key path of the abscissa p ("" : no order fitted)
  bool inverse = false;           ///< p = 1 / value (e.g. substeps K, where larger is finer)
  std::size_t reference = 0;      ///< index (in `runs`) of the run "finest" metrics compare with
  std::vector<std::size_t> runs;  ///< indices into StudyConfig::runs, in the study's order
};

/// Where a metric's reference value comes from.
enum class StudyReference { exact, finest, reference_run };

/// One error metric. Kinds and statistics:
///  - particle: quantity x|y|theta|u|v|omega|speed of `body`, statistic
///      end (last output), at (time t, linear in time), mean (time mean over `window`,
///      trapezoidal rule), trajectory (max over the run's output times t <= until of the
///      difference to the reference run's series, interpolated linearly in time; quantity may
///      also be position |X - X_ref| or velocity |U - U_ref|; body -1 = the largest over bodies);
///  - event: kissing (first minimum of the surface gap of two disks that is the smallest
///      sample within +-span, that window inside the run, refined by the vertex of the parabola
///      through the three samples around it), drafting (first time the surface gap falls below
///      `gap`, linear in time) or tumbling (first time the line of centres passes horizontal,
///      linear in time), in s;
///  - probe: quantity u|v|p of probe `probe` at the last output time, statistic profile (max or
///      rms difference along the probe to an exact polynomial in x or y, to a table of published
///      values at points of x or y, or to the reference run's probe at the same points) or point
///      (the sample nearest `point`).
struct StudyMetric {
  std::string name;
  std::string description;
  std::string kind;       ///< particle | event | probe
  std::string quantity;   ///< particle: x y theta u v omega speed position velocity; probe: u v p
  std::string statistic;  ///< particle: end at mean trajectory; probe: profile point
  std::string event;      ///< event: kissing | drafting | tumbling
  int body = 0;           ///< particle: body index (-1: every body, trajectory only)
  int other = 1;          ///< event: the second body
  double t = 0.0;         ///< particle/at: time, s
  std::array<double, 2> window{0.0, 0.0};  ///< particle/mean: [t0, t1], s
  double until = -1.0;                     ///< particle/trajectory: last time, s (< 0: the end)
  double span = 0.1;  ///< event/kissing: a minimum must be the smallest sample within +-span, s
  double gap = 0.0;   ///< event/drafting: the surface gap threshold, cm
  std::string probe;  ///< probe: name in output.probes
  std::string norm = "max";               ///< probe/profile: max | rms
  std::array<double, 2> point{0.0, 0.0};  ///< probe/point: the sample nearest this point, cm
  StudyReference reference = StudyReference::finest;
  double exact = std::numeric_limits<double>::quiet_NaN();  ///< exact value (scalar metrics)
  std::string variable = "y";                               ///< exact polynomial: x or y
  std::vector<std::pair<int, double>> polynomial;           ///< (power, coefficient) terms
  /// Exact (or published) values of a profile at points of the variable: (at, value) rows;
  /// the probe is interpolated linearly in the variable at each `at`.
  std::vector<std::pair<double, double>> table;
  bool relative = false;              ///< error divided by the reference's magnitude
  std::vector<std::string> families;  ///< families it applies to (empty: all)

  bool applies_to(const std::string& family) const;
  /// Short text for tables and legends: "exact", "finest of each family", "reference run".
  std::string reference_text() const;
};

/// A fully read, validated study.
struct StudyConfig {
  std::string file;         ///< the study file
  std::string name;         ///< default: file name without extension
  std::string description;  ///< free text (cite the source of exact values here)
  std::string scene_file;   ///< the scene, as a path usable from the current folder
  int threads = 1;          ///< OpenMP threads of each run
  std::vector<StudyFamily> families;
  std::vector<StudyRun> runs;                ///< every run, families in order, reference last
  std::optional<std::size_t> reference_run;  ///< index in `runs` of the study's reference run
  std::vector<StudyMetric> metrics;
  std::string text;  ///< the study file as read (copied into the output folder)
};

/// Reads and validates STUDY.json; throws ConfigError (file, JSON path, rule) on bad input.
StudyConfig load_study(const std::string& file);

/// The STUDY.json key reference as a Markdown table (same walk as the reader).
std::string study_reference_markdown();

/// Looks up a scene key path (`fluid.h`, `particles.list.0.x`) in a resolved scene (JSON text);
/// returns the value as JSON text, or "" if absent.
std::string scene_value(const std::string& resolved_json, const std::string& key_path);

}  // namespace dlm::study
