// The training report: every stage's loss curve as an SVG chart (raw and a moving average) and
// a table of what each stage ran, from the loss.csv and done.json files the stages wrote.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/train/trainer.h"

namespace socnav::model::train {
namespace {

namespace fs = std::filesystem;

struct Curve {
  std::vector<double> step, loss;
};

Curve read_curve(const fs::path& csv) {
  Curve c;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string step, epoch, loss;
    if (!std::getline(ss, step, ',') || !std::getline(ss, epoch, ',') || !std::getline(ss, loss, ',')) continue;
    c.step.push_back(std::stod(step));
    c.loss.push_back(std::stod(loss));
  }
  return c;
}

std::string svg_chart(const Curve& c, const std::string& title) {
  const double w = 640, h = 280, left = 60, right = 20, top = 30, bottom = 40;
  double x_max = c.step.empty() ? 1 : c.step.back();
  double y_min = 0, y_max = 0;
  for (double v : c.loss)
    if (std::isfinite(v)) y_max = std::max(y_max, v), y_min = std::min(y_min, v);
  if (y_max <= y_min) y_max = y_min + 1;
  auto px = [&](double s) { return left + (w - left - right) * s / std::max(1.0, x_max); };
  auto py = [&](double v) { return top + (h - top - bottom) * (1 - (v - y_min) / (y_max - y_min)); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\">" << title << "</text>\n"
    << "<line x1=\"" << left << "\" y1=\"" << h - bottom << "\" x2=\"" << w - right << "\" y2=\"" << h - bottom
    << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\""
    << h - bottom << "\" stroke=\"black\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    double v = y_min + (y_max - y_min) * k / 4.0;
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3g", v);
    o << "<text x=\"5\" y=\"" << py(v) + 4 << "\" font-family=\"sans-serif\" font-size=\"11\">" << buf << "</text>\n";
  }
  o << "<text x=\"" << w - right - 60 << "\" y=\"" << h - 10 << "\" font-family=\"sans-serif\" font-size=\"11\">step "
    << static_cast<long>(x_max) << "</text>\n";
  auto polyline = [&](const std::vector<double>& ys, const char* colour, double width) {
    o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\" points=\"";
    for (size_t i = 0; i < ys.size(); ++i)
      if (std::isfinite(ys[i])) o << px(c.step[i]) << "," << py(ys[i]) << " ";
    o << "\"/>\n";
  };
  polyline(c.loss, "#9db4d8", 1);
  // Moving average over ~2% of the steps.
  const size_t win = std::max<size_t>(1, c.loss.size() / 50);
  std::vector<double> avg(c.loss.size());
  double sum = 0;
  for (size_t i = 0; i < c.loss.size(); ++i) {
    sum += c.loss[i];
    if (i >= win) sum -= c.loss[i - win];
    avg[i] = sum / static_cast<double>(std::min(i + 1, win));
  }
  polyline(avg, "#1f4e9c", 2);
  o << "</svg>\n";
  return o.str();
}

}  // namespace

std::string write_training_report(const TrainConfig& c) {
  const fs::path out(c.out);
  std::vector<std::pair<std::string, fs::path>> runs = {{"foundation (SigLIP)", out / "foundation" / "vision"},
                                                       {"foundation (LM)", out / "foundation" / "lm"}};
  std::vector<fs::path> others;
  if (fs::exists(out))
    for (const auto& e : fs::directory_iterator(out))
      if (e.is_directory() && (e.path().filename().string().rfind("sft-", 0) == 0 ||
                               e.path().filename().string().rfind("dpo-", 0) == 0))
        others.push_back(e.path());
  std::sort(others.begin(), others.end());
  for (const auto& p : others) runs.emplace_back(p.filename().string(), p);

  std::ostringstream md;
  md << "# Training report\n\nConfig: `" << c.source << "`, data: `" << c.data << "`, seed " << c.seed
     << ". Curves: raw loss per step (light) and its moving average (dark).\n\n"
     << "| stage | steps | wall s | final loss | settings |\n|---|---|---|---|---|\n";
  std::ostringstream charts;
  for (const auto& [name, dir] : runs) {
    const fs::path csv = dir / "loss.csv";
    if (!fs::exists(csv)) continue;
    Curve curve = read_curve(csv);
    std::string file = "loss-" + name + ".svg";
    for (char& ch : file)
      if (ch == ' ' || ch == '(' || ch == ')' || ch == '+') ch = '_';
    std::ofstream(out / file) << svg_chart(curve, name);
    charts << "## " << name << "\n\n![" << name << "](" << file << ")\n\n";
    // done.json sits in the stage folder (foundation's in its parent).
    fs::path done = fs::exists(dir / "done.json") ? dir / "done.json" : dir.parent_path() / "done.json";
    std::string steps = std::to_string(curve.step.size()), secs = "-", loss = "-", settings = "(running)";
    if (!curve.loss.empty()) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.4f", curve.loss.back());
      loss = buf;
    }
    std::ifstream in(done);
    if (in) {
      auto j = nlohmann::json::parse(in, nullptr, false);
      if (j.is_object()) {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.0f", j.value("seconds", 0.0));
        secs = buf;
        settings = j.contains("settings") ? j["settings"].dump() : "";
      }
    }
    md << "| " << name << " | " << steps << " | " << secs << " | " << loss << " | `" << settings << "` |\n";
  }
  md << "\n" << charts.str();
  fs::create_directories(out);
  const fs::path report = out / "report.md";
  std::ofstream(report) << md.str();
  return report.string();
}

}  // namespace socnav::model::train
