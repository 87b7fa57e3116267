#include "study/StudyReport.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "io/JsonReader.hpp"
#include "io/RunRecord.hpp"
#include "study/StudyMetrics.hpp"

namespace dlm::study {

using io::format_number;
using io::utc_now;
using io::version_string;
using io::write_file_atomically;

namespace {

namespace fs = std::filesystem;

std::string num(double x, const char* f = "%.10g") {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

/// s += parts..., one append each (GCC 12 warns falsely, -Wrestrict, on "," + std::string&&).
template <class... T>
void append(std::string& s, const T&... parts) {
  (s.append(parts), ...);
}

std::string md_num(double x, const char* f = "%.3g") {
  const std::string s = num(x, f);
  return s.empty() ? "-" : s;
}

/// A Markdown table cell: '|' escaped.
std::string md_cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string unquote(const std::string& json_text) {
  if (json_text.size() >= 2 && json_text.front() == '"' && json_text.back() == '"')
    return json_text.substr(1, json_text.size() - 2);
  return json_text;
}

/// Every key any run overrides, in order of first appearance.
std::vector<std::string> parameter_keys(const StudyConfig& s) {
  std::vector<std::string> keys;
  for (const auto& r : s.runs)
    for (const auto& [k, v] : r.own)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

/// Index of the run the metric compares run `i` with (nullopt: exact value).
std::optional<std::size_t> reference_of(const StudyConfig& s, const StudyMetric& m, std::size_t i) {
  if (m.reference == StudyReference::exact) return std::nullopt;
  if (m.reference == StudyReference::reference_run) return *s.reference_run;
  for (const auto& f : s.families)
    if (f.name == s.runs[i].family) return f.reference;
  return i;  // the reference run compared with itself (finest metrics)
}

bool evaluated(const StudyConfig& s, const StudyMetric& m, std::size_t i) {
  const bool is_ref = s.reference_run && i == *s.reference_run;
  return is_ref ? m.reference == StudyReference::reference_run  // as checked in load_study
                : m.applies_to(s.runs[i].family);
}

}  // namespace

StudyResults evaluate_study(const StudyConfig& s, const std::vector<RunOutcome>& outcomes,
                            const std::vector<std::string>& run_dirs) {
  StudyResults res;
  const std::size_t n = s.runs.size();
  std::vector<std::optional<RunOutputs>> data(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (outcomes[i].status != "done") continue;
    try {
      data[i] = read_run_outputs(run_dirs[i], s.runs[i].radii);
    } catch (const std::exception& e) {
      res.warnings.push_back(s.runs[i].id + ": " + e.what());
    }
  }
  res.metrics.assign(n, std::vector<MetricResult>(s.metrics.size()));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < s.metrics.size(); ++k) {
      const auto& m = s.metrics[k];
      if (!evaluated(s, m, i)) continue;
      const auto ref = reference_of(s, m, i);
      auto& r = res.metrics[i][k];
      r.reference = ref ? s.runs[*ref].id : "exact";
      if (!data[i]) continue;
      r.value = metric_value(m, *data[i]);
      if (ref && !data[*ref]) {
        res.warnings.push_back(s.runs[i].id + ": " + m.name + ": the reference run " +
                               s.runs[*ref].id + " did not finish; no error");
        continue;
      }
      r.error = metric_error(m, *data[i], ref ? &*data[*ref] : nullptr);
    }
  }
  for (const auto& f : s.families) {
    for (std::size_t k = 0; k < s.metrics.size(); ++k) {
      const auto& m = s.metrics[k];
      if (!m.applies_to(f.name)) continue;
      StudyOrder o;
      o.family = f.name;
      o.metric = m.name;
      o.parameter = f.parameter.empty() ? "" : (f.inverse ? "1/" : "") + f.parameter;
      std::vector<double> p, e;
      for (std::size_t i : f.runs) {
        if (m.reference == StudyReference::finest && i == f.reference) continue;
        const double err = res.metrics[i][k].error;
        if (outcomes[i].status != "done" || !(err > 0.0) || !std::isfinite(s.runs[i].abscissa))
          continue;
        p.push_back(s.runs[i].abscissa);
        e.push_back(err);
      }
      o.points = static_cast<int>(p.size());
      if (!f.parameter.empty()) o.order = observed_order(p, e);
      res.orders.push_back(o);
    }
  }
  return res;
}

void write_study_tables(const StudyConfig& s, const std::vector<RunOutcome>& outcomes,
                        const StudyResults& res, const std::string& dir) {
  const auto keys = parameter_keys(s);
  // study.csv
  std::string csv = "family,run,status,exit_code,reused";
  for (const auto& k : keys) append(csv, ",", csv_cell(k));
  csv += ",p,wall_seconds,steps,t_end,peak_rss_mb";
  for (const auto& m : s.metrics)
    csv += "," + m.name + "," + m.name + "_error," + m.name + "_reference";
  csv += ",message\n";
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const auto& r = s.runs[i];
    const auto& o = outcomes[i];
    csv += r.family + "," + r.id + "," + o.status + "," + std::to_string(o.exit_code) + "," +
           (o.reused ? "yes" : "no");
    for (const auto& k : keys) append(csv, ",", csv_cell(unquote(scene_value(r.resolved_json, k))));
    append(csv, ",", num(r.abscissa), ",", num(o.wall_seconds, "%.6g"), ",",
           std::to_string(o.steps), ",", num(o.t_end), ",", num(o.peak_rss_mb, "%.4g"));
    for (std::size_t k = 0; k < s.metrics.size(); ++k) {
      const auto& mr = res.metrics[i][k];
      append(csv, ",", num(mr.value), ",", num(mr.error), ",", mr.reference);
    }
    append(csv, ",", csv_cell(o.message), "\n");
  }
  write_file_atomically((fs::path(dir) / "study.csv").string(), csv);

  // orders.csv
  std::string oc = "family,metric,parameter,order,points,reference\n";
  for (const auto& o : res.orders) {
    const auto& m = *std::find_if(s.metrics.begin(), s.metrics.end(),
                                  [&](const StudyMetric& x) { return x.name == o.metric; });
    oc += o.family + "," + o.metric + "," + o.parameter + "," + num(o.order, "%.4g") + "," +
          std::to_string(o.points) + "," + csv_cell(m.reference_text()) + "\n";
  }
  write_file_atomically((fs::path(dir) / "orders.csv").string(), oc);

  // study.md
  std::string md = "# Study `" + s.name + "`\n\n";
  if (!s.description.empty()) md += s.description + "\n\n";
  md += "Scene `" + fs::path(s.scene_file).filename().string() + "`, " +
        std::to_string(s.runs.size()) + " runs, " + std::to_string(s.threads) +
        " thread(s) per run; dlmfd " + version_string() + ", " + utc_now() + ".\n\n";
  md += "## Metrics\n\n| metric | what | reference | error |\n|---|---|---|---|\n";
  for (const auto& m : s.metrics) {
    std::string what = m.description.empty() ? m.kind + " " + m.quantity : m.description;
    std::string ref = m.reference_text();
    if (m.reference == StudyReference::exact && !m.table.empty())
      ref += " (a table of " + std::to_string(m.table.size()) + " values in " + m.variable + ")";
    else if (m.reference == StudyReference::exact && m.polynomial.empty())
      ref += " (" + format_number(m.exact) + ")";
    if (m.reference == StudyReference::exact && !m.polynomial.empty()) {
      std::string poly;
      for (const auto& [pw, c] : m.polynomial) {
        if (!poly.empty()) poly += c < 0.0 ? " - " : " + ";
        poly += format_number(poly.empty() ? c : std::abs(c));
        if (pw > 0) append(poly, " ", m.variable);
        if (pw > 1) append(poly, "^", std::to_string(pw));
      }
      ref += ": " + poly;
    }
    md += "| `" + m.name + "` | " + md_cell(what) + " | " + md_cell(ref) + " | " +
          (m.relative ? "relative" : "absolute") +
          (m.families.empty() ? ""
                              : " (families: " +
                                    [&] {
                                      std::string f;
                                      for (const auto& x : m.families)
                                        f += (f.empty() ? "" : ", ") + x;
                                      return f;
                                    }() +
                                    ")") +
          " |\n";
  }
  md += "\n## Runs\n\n| run | p | status | wall (s) | steps | peak MB |";
  for (const auto& m : s.metrics) md += " `" + m.name + "` |";
  md += "\n|---|---|---|---|---|---|";
  for (std::size_t k = 0; k < s.metrics.size(); ++k) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const auto& r = s.runs[i];
    const auto& o = outcomes[i];
    std::string p;  // the family's parameter, else the run's own overrides
    for (const auto& [key, value] : r.own) append(p, p.empty() ? "" : ", ", key, " = ", value);
    if (p.empty()) p = "-";
    for (const auto& f : s.families)
      if (f.name == r.family && !f.parameter.empty())
        p = (f.inverse ? "1/" : "") + f.parameter + " = " + md_num(r.abscissa, "%.6g");
    md += "| " + r.id + " | " + p + " | " + o.status + (o.reused ? " (reused)" : "") + " | " +
          md_num(o.wall_seconds) + " | " + std::to_string(o.steps) + " | " + md_num(o.peak_rss_mb) +
          " |";
    for (std::size_t k = 0; k < s.metrics.size(); ++k) {
      const auto& mr = res.metrics[i][k];
      if (mr.reference.empty()) {
        md += " |";
      } else if (mr.reference == r.id) {
        md += " (reference) |";
      } else {
        append(md, " ", md_num(mr.error), " |");
      }
    }
    md += "\n";
  }
  md +=
      "\nCells are errors (value in study.csv); \"(reference)\" marks the run a family's "
      "errors are measured against.\n\n## Observed orders\n\nLeast-squares slope of log error "
      "against log p over each family's finished runs, its reference run excluded.\n\n"
      "| family | p |";
  for (const auto& m : s.metrics) md += " `" + m.name + "` |";
  md += "\n|---|---|";
  for (std::size_t k = 0; k < s.metrics.size(); ++k) md += "---|";
  md += "\n";
  for (const auto& f : s.families) {
    md += "| " + f.name + " | " +
          (f.parameter.empty() ? "-" : (f.inverse ? "1/" : "") + f.parameter) + " |";
    for (const auto& m : s.metrics) {
      std::string cell = " ";
      for (const auto& o : res.orders)
        if (o.family == f.name && o.metric == m.name) {
          cell.clear();
          append(cell, " ", md_num(o.order, "%.3g"), " (", std::to_string(o.points), " runs) ");
        }
      md += cell + "|";
    }
    md += "\n";
  }
  if (!res.warnings.empty()) {
    md += "\n## Warnings\n\n";
    for (const auto& w : res.warnings) md += "- " + w + "\n";
  }
  write_file_atomically((fs::path(dir) / "study.md").string(), md);
}

}  // namespace dlm::study
