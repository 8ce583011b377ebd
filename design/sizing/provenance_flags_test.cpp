// The honest-flags test: walks the shipped rig profile (data/rig/forcebot.yaml, `<key>_verified` beside
// `<key>_source`) and the catalog (data/catalog/*.yaml, every {value, source, verified} map) and refuses a
// `verified: true` that
//   - has no source, or a source that names no primary source (the paper's section or table, a maker's
//     catalogue or manual, or a definition),
//   - calls itself an estimate, an inference, a derivation, an assumption, a setting or a choice, or
//   - quotes its source (text after a ':') but the number appears nowhere in the quote (in any power-of-ten
//     scaling of the unit: 0.240 m is "240 mm", 0.97 is "97 %", 0.001 s is "1000 Hz" read as 1/1000).
// It reads the YAML itself (yaml-cpp), not through the loaders, so a loader that dropped a flag cannot hide it.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Why a verified: true with this source and value is refused ("" = accepted).
std::string Refusal(const std::string& source, const YAML::Node& value) {
  const std::string s = Lower(source);
  if (s.empty()) return "verified: true without a source";
  static const char* const kPrimary[] = {"paper sec", "paper table", "pde2600pnuk p.", "yaskawa", "beckhoff",
                                         "definition"};
  bool primary = false;
  for (const char* p : kPrimary) primary |= s.find(p) != std::string::npos;
  if (!primary) return "verified: true but the source names no primary source (paper section/table, catalogue page, manual)";
  static const char* const kNotRead[] = {"estimate", "infer", "derived", "assum", "setting", "chosen", "impl",
                                         "recalled", "stand-in", "assigned"};
  for (const char* w : kNotRead) {
    if (s.find(w) != std::string::npos) return std::string("verified: true but the source says '") + w + "'";
  }
  // A bare citation (no ':') points the reader to the page, and a definition (the direct drive's ratio 1) is
  // its own source; a source that quotes (after a ':') must contain the number it vouches for.
  if (source.find(':') == std::string::npos || s.rfind("definition", 0) == 0 || !value || !value.IsScalar()) return "";
  double v = 0;
  try {
    v = value.as<double>();
  } catch (const YAML::BadConversion&) {
    return "";  // a name (motor, gearbox, stage id): no number to find
  }
  if (!std::isfinite(v)) return "";
  // Every number in the source ("2,000" is 2000), compared in every decimal scaling.
  static const std::regex kNumber(R"((\d+(?:,\d{3})*(?:\.\d+)?))");
  for (auto it = std::sregex_iterator(source.begin(), source.end(), kNumber); it != std::sregex_iterator(); ++it) {
    std::string t = (*it)[1].str();
    t.erase(std::remove(t.begin(), t.end(), ','), t.end());
    const double x = std::stod(t);
    for (int k = -6; k <= 6; ++k) {
      if (std::fabs(x * std::pow(10.0, k) - std::fabs(v)) <= 1e-9 * std::max(std::fabs(v), 1e-12)) return "";
    }
  }
  return "verified: true but the value " + value.Scalar() + " appears nowhere in its source";
}

struct Finding {
  std::string where, why;
};

// Profile: for every `<k>_verified: true` in a map, `<k>_source` beside it.
void WalkProfile(const YAML::Node& n, const std::string& path, std::vector<Finding>& out, int& checked) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      const std::string here = path.empty() ? k : path + "." + k;
      const std::string suffix = "_verified";
      if (k.size() > suffix.size() && k.compare(k.size() - suffix.size(), suffix.size(), suffix) == 0) {
        if (!kv.second.IsScalar() || !kv.second.as<bool>()) continue;
        ++checked;
        const std::string base = k.substr(0, k.size() - suffix.size());
        const YAML::Node src = n[base + "_source"];
        const std::string why = Refusal(src && src.IsScalar() ? src.Scalar() : "", n[base]);
        if (!why.empty()) out.push_back({here, why});
      } else {
        WalkProfile(kv.second, here, out, checked);
      }
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) WalkProfile(n[i], path + "[" + std::to_string(i) + "]", out, checked);
  }
}

// Catalog: every map with `verified: true` has a `source` that passes.
void WalkCatalog(const YAML::Node& n, const std::string& path, std::vector<Finding>& out, int& checked) {
  if (n.IsMap()) {
    const YAML::Node ver = n["verified"];
    if (ver && ver.IsScalar() && ver.as<bool>()) {
      ++checked;
      const YAML::Node src = n["source"];
      const std::string why = Refusal(src && src.IsScalar() ? src.Scalar() : "", n["value"]);
      if (!why.empty()) out.push_back({path, why});
    }
    for (const auto& kv : n) {
      std::string k = kv.first.Scalar();
      if (kv.second.IsMap() && kv.second["id"]) k += "[" + kv.second["id"].Scalar() + "]";
      WalkCatalog(kv.second, path + "." + k, out, checked);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = n[i].IsMap() && n[i]["id"] ? n[i]["id"].Scalar() : std::to_string(i);
      WalkCatalog(n[i], path + "[" + k + "]", out, checked);
    }
  }
}

std::string Report(const std::vector<Finding>& f) {
  std::string s;
  for (const auto& x : f) s += "\n  " + x.where + ": " + x.why;
  return s;
}

TEST(ProvenanceFlags, RefusalRulesBite) {
  // The rules themselves, on sources that must be refused and ones that must pass.
  EXPECT_NE(Refusal("", YAML::Node(5000)), "");
  EXPECT_NE(Refusal("paper Table 1: 1667 rpm after 3:1 and 500 after 10:1 imply 5000 rpm", YAML::Node(5000)), "");
  EXPECT_NE(Refusal("setting: covers the mocap peaks", YAML::Node(30)), "");
  EXPECT_NE(Refusal("Beckhoff AG2250 PLE080: 98 to 96 %", YAML::Node(0.95)), "");  // 0.95 is not stated
  EXPECT_NE(Refusal("a forum post: 71 N·m", YAML::Node(71)), "");                    // not a primary source
  EXPECT_EQ(Refusal("Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-04A)", YAML::Node(1.27)), "");  // a bare citation
  EXPECT_EQ(Refusal("Parker PDE2600PNUK p. 310, table T1: linear motion per revolution 240 mm", YAML::Node(0.240)), "");
  EXPECT_EQ(Refusal("paper sec 2.2: 'a 2,000-watt servo motor'", YAML::Node(2000)), "");
  EXPECT_EQ(Refusal("paper sec 6: actuator speed limited to 1000 mm/s", YAML::Node(1.0)), "");
  EXPECT_EQ(Refusal("Beckhoff AG3400 NPT035 MF: 97 %", YAML::Node(0.97)), "");
}

TEST(ProvenanceFlags, ShippedProfileVerifiedOnlyWhereItsSourceStatesIt) {
  const YAML::Node root = YAML::LoadFile(kRoot + "/data/rig/forcebot.yaml");
  std::vector<Finding> bad;
  int checked = 0;
  WalkProfile(root, "", bad, checked);
  EXPECT_GT(checked, 10) << "the walk found too few verified flags: is it reading the right file?";
  EXPECT_TRUE(bad.empty()) << "data/rig/forcebot.yaml:" << Report(bad);
}

TEST(ProvenanceFlags, ShippedCatalogVerifiedOnlyWhereItsSourceStatesIt) {
  std::vector<Finding> bad;
  int checked = 0;
  for (const char* file : {"motors.yaml", "gearboxes.yaml", "linear_stages.yaml"}) {
    const YAML::Node root = YAML::LoadFile(kRoot + "/data/catalog/" + file);
    WalkCatalog(root, file, bad, checked);
  }
  EXPECT_GT(checked, 50);
  EXPECT_TRUE(bad.empty()) << "data/catalog:" << Report(bad);
}

}  // namespace
