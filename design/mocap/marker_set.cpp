// Marker recognition from names (see marker_set.hpp). Offline.
#include "design/mocap/marker_set.hpp"

#include <algorithm>
#include <cctype>

#include "control/common/input_error.hpp"
#include "design/mocap/text.hpp"

namespace forcebot::mocap {

namespace {

using Part = MarkerRole::Part;

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool IsSep(char c) { return !std::isalnum(static_cast<unsigned char>(c)); }

// The part a run of tokens names (joined without separators), and how many tokens it used.
Part PartOfJoined(const std::string& j) {
  static const char* heel[] = {"heel", "calc", "calcn", "hee", "hel", "calcaneus"};
  static const char* toe[] = {"toe", "toetip", "tip", "toet", "ttip"};
  static const char* meta1[] = {"mt1", "1mt", "meta1", "1meta", "met1", "mth1", "mt1h", "toemed", "toemedial"};
  static const char* meta5[] = {"mt5", "5mt", "meta5", "5meta", "met5", "mth5", "mt5h", "toelat", "toelateral"};
  static const char* pelvis[] = {"asis", "asi", "psis", "psi", "sacral", "sacrum", "sacr", "s2", "vsacral"};
  auto in = [&](const auto& list) { return std::find(std::begin(list), std::end(list), j) != std::end(list); };
  if (in(heel)) return Part::kHeel;
  if (in(meta1)) return Part::kMeta1;
  if (in(meta5)) return Part::kMeta5;
  if (in(toe)) return Part::kToe;
  if (in(pelvis)) return Part::kPelvis;
  return Part::kNone;
}

// The best part among the contiguous token runs; rank 0 when the run is every token.
MarkerRole RoleOfTokens(const std::vector<std::string>& t, char side) {
  MarkerRole best;
  best.side = side;
  for (std::size_t len = t.size(); len >= 1; --len) {
    for (std::size_t b = 0; b + len <= t.size(); ++b) {
      std::string j;
      for (std::size_t k = b; k < b + len; ++k) j += t[k];
      const Part p = PartOfJoined(j);
      if (p == Part::kNone) continue;
      if (p == Part::kToe && j == "tip" && t.size() > 1) continue;  // "tip" alone names a toe tip only alone
      best.part = p;
      best.rank = len == t.size() ? 0 : 1;
      return best;
    }
  }
  return best;
}

char SideOfToken(const std::string& t) {
  if (t == "r" || t == "right") return 'R';
  if (t == "l" || t == "left") return 'L';
  return '?';
}

}  // namespace

std::vector<std::string> MarkerTokens(const std::string& name) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(text::Lower(cur));
    cur.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (IsSep(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const char p = cur.back();
      const bool camel = std::islower(static_cast<unsigned char>(p)) && std::isupper(static_cast<unsigned char>(c));
      const bool digit_change = (std::isdigit(static_cast<unsigned char>(p)) != 0) !=
                                (std::isdigit(static_cast<unsigned char>(c)) != 0);
      if (camel || digit_change) flush();
    }
    cur += c;
  }
  flush();
  return out;
}

MarkerRole ClassifyMarker(const std::string& name) {
  std::vector<std::string> t = MarkerTokens(name);
  if (t.empty()) return {};
  char side = SideOfToken(t.front());
  if (side != '?' && t.size() > 1) {
    t.erase(t.begin());
  } else if (SideOfToken(t.back()) != '?' && t.size() > 1) {
    side = SideOfToken(t.back());
    t.pop_back();
  } else {
    // A side glued to a short code: RHEE, LTOE, RASI, RightHeel written RIGHTHEEL, RMT5 (rmt 5).
    for (const char* prefix : {"right", "left", "r", "l"}) {
      const std::string p(prefix);
      const std::string& f = t.front();
      if (f.size() <= p.size() || f.compare(0, p.size(), p) != 0) continue;
      std::vector<std::string> rest = t;
      rest.front() = f.substr(p.size());
      const MarkerRole r = RoleOfTokens(rest, SideOfToken(p));
      if (r.part != Part::kNone && r.rank == 0) return r;
    }
  }
  return RoleOfTokens(t, side);
}

namespace {

const char* PartName(Part p) {
  switch (p) {
    case Part::kHeel: return "heel";
    case Part::kToe: return "toe";
    case Part::kMeta1: return "first metatarsal";
    case Part::kMeta5: return "fifth metatarsal";
    case Part::kPelvis: return "pelvis";
    case Part::kNone: break;
  }
  return "none";
}

// The markers of `available` naming (side, part) at the best rank present; empty if none.
std::vector<std::string> Candidates(const std::vector<std::string>& available, char side, Part part) {
  std::vector<std::string> best;
  int best_rank = 99;
  for (const std::string& a : available) {
    const MarkerRole r = ClassifyMarker(a);
    if (r.part != part || r.side != side) continue;
    if (r.rank < best_rank) {
      best.clear();
      best_rank = r.rank;
    }
    if (r.rank == best_rank) best.push_back(a);
  }
  return best;
}

// One slot (e.g. right heel) from the names; throws on an ambiguous set. "" if none.
std::string Recognise(const std::vector<std::string>& available, char side, Part part, const std::string& slot,
                      const std::string& file) {
  const std::vector<std::string> c = Candidates(available, side, part);
  if (c.size() > 1)
    throw InputError(file + ": ambiguous marker set: " + std::to_string(c.size()) + " markers name the " + slot +
                     " (" + text::JoinNames(c) + "); say which with --" +
                     (side == 'R' ? std::string("right-") : std::string("left-")) +
                     (part == Part::kHeel ? "heel" : "toe") + " (or foot_markers in the manifest)");
  return c.empty() ? std::string() : c.front();
}

struct Slot {
  const char* name;  // "right heel"
  char side;
  Part part;
  std::string* value;
  std::string* source;
};

void RecogniseToe(const std::vector<std::string>& available, const Slot& s, const std::string& file,
                  MarkerChoice& c) {
  *s.value = Recognise(available, s.side, Part::kToe, s.name, file);
  if (!s.value->empty()) {
    *s.source = "recognised from its name (toe, side " + std::string(1, s.side) + ")";
    return;
  }
  const std::string side = s.side == 'R' ? "right" : "left";
  const std::string m1 = Recognise(available, s.side, Part::kMeta1, side + " first metatarsal", file);
  const std::string m5 = Recognise(available, s.side, Part::kMeta5, side + " fifth metatarsal", file);
  if (m1.empty() || m5.empty()) return;
  const VirtualMarker v{m1 + "+" + m5 + " midpoint", m1, m5};
  c.virtual_markers.push_back(v);
  *s.value = v.name;
  *s.source = "no toe marker: midpoint of the first and fifth metatarsal markers " + m1 + " and " + m5;
}

}  // namespace

MarkerChoice ChooseMarkers(const std::vector<std::string>& available, const std::vector<MarkerRequest>& requests,
                           bool need_pelvis, const std::string& file) {
  MarkerChoice c;
  const Slot slots[4] = {{"right heel", 'R', Part::kHeel, &c.right_heel, &c.right_heel_source},
                         {"right toe", 'R', Part::kToe, &c.right_toe, &c.right_toe_source},
                         {"left heel", 'L', Part::kHeel, &c.left_heel, &c.left_heel_source},
                         {"left toe", 'L', Part::kToe, &c.left_toe, &c.left_toe_source}};
  for (const MarkerRequest& r : requests) {
    const std::string* req[4] = {&r.right_heel, &r.right_toe, &r.left_heel, &r.left_toe};
    for (int s = 0; s < 4; ++s) {
      if (slots[s].value->empty() && !req[s]->empty()) {
        *slots[s].value = *req[s];
        *slots[s].source = r.source;
      }
    }
    if (c.pelvis.empty() && !r.pelvis.empty()) {
      c.pelvis = r.pelvis;
      c.pelvis_source = r.source;
    }
  }
  for (const Slot& s : slots) {
    if (!s.value->empty()) {
      if (!Has(available, *s.value))
        throw InputError(file + ": " + s.name + " marker '" + *s.value + "' (from " + *s.source +
                         ") not found; the file has: " + text::JoinNames(available));
    } else if (s.part == Part::kToe) {
      RecogniseToe(available, s, file, c);
    } else {
      *s.value = Recognise(available, s.side, s.part, s.name, file);
      if (!s.value->empty()) *s.source = "recognised from its name (heel, side " + std::string(1, s.side) + ")";
    }
    if (s.value->empty())
      throw InputError(file + ": no " + std::string(s.name) + " marker recognised (a " + PartName(s.part) +
                       " name such as heel, calc, HEE, toe, toe_tip, TOE, or first and fifth metatarsal markers, "
                       "with a side R/L, r/l, Right/Left); name it (--" +
                       (s.side == 'R' ? std::string("right-") : std::string("left-")) +
                       (s.part == Part::kHeel ? "heel" : "toe") + "). The file has: " + text::JoinNames(available));
    c.notes.push_back(std::string(s.name) + " marker " + *s.value + " (" + *s.source + ")");
  }
  if (c.pelvis.empty()) {
    for (const std::string& a : available)
      if (ClassifyMarker(a).part == Part::kPelvis) c.pelvis.push_back(a);
    if (!c.pelvis.empty()) c.pelvis_source = "recognised from their names (ASIS, PSIS, sacrum)";
  } else {
    for (const std::string& p : c.pelvis)
      if (!Has(available, p))
        throw InputError(file + ": pelvis marker '" + p + "' not found; the file has: " + text::JoinNames(available));
  }
  if (!c.pelvis.empty()) c.notes.push_back("pelvis markers " + text::JoinNames(c.pelvis) + " (" + c.pelvis_source + ")");
  if (need_pelvis && c.pelvis.empty())
    throw InputError(file + ": no pelvis marker recognised (ASIS, PSIS, sacrum or S2 in any case and separator); "
                     "the walking direction and speed need them: name them or give the speed. The file has: " +
                     text::JoinNames(available));
  return c;
}

}  // namespace forcebot::mocap
