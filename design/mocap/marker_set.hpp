// Marker recognition for the platform reference point (midpoint of a heel and a toe marker) and for
// the pelvis markers that give the walking direction and speed. Offline.
// Names are read, not looked up in a list of known sets: each name is split into lower-case tokens at
// separators ('.', '_', '-', ' '), at lower-to-upper case changes and at letter-digit changes
// ("R.Toe.Tip" -> r toe tip, "RightHeel" -> right heel, "r_5meta" -> r 5 meta); the side is a token
// r/l/right/left at either end, or an R/L glued to a known short code ("RHEE", "LTOE", "RASI").
//   heel: heel, calc, calcn, hee, hel       toe: toe, toe tip, toetip, tip (not toe lat / toe med)
//   first / fifth metatarsal: mt1 mt5 1mt 5mt meta1 5meta met1 met5 mth1 mth5 toe med / toe lat
//   pelvis: asis asi psis psi sacral sacrum sacr s2 (any side, any prefix)
// A name whose tokens are only the side and the part ranks above one with extra tokens (r_calc above
// r_calc_study). When no toe marker exists, the toe is the midpoint of the first and fifth metatarsal
// markers of that foot (a virtual marker the caller builds). Two names of the same best rank for one
// slot are an ambiguous set: an error listing the candidates. Requests (options, then the manifest)
// override per name. Errors (forcebot::InputError) list the available markers.
#pragma once

#include <string>
#include <vector>

namespace forcebot::mocap {

// What a marker name says about itself.
struct MarkerRole {
  enum class Part { kNone, kHeel, kToe, kMeta1, kMeta5, kPelvis };
  char side = '?';          // 'R', 'L' or '?'
  Part part = Part::kNone;
  int rank = 0;             // 0: side and part only; 1: extra tokens too
};

MarkerRole ClassifyMarker(const std::string& name);

// The name's lower-case tokens (see the top of this file).
std::vector<std::string> MarkerTokens(const std::string& name);

struct MarkerRequest {
  std::string right_heel, right_toe, left_heel, left_toe;  // empty: not requested
  std::vector<std::string> pelvis;                         // empty: not requested
  std::string source;                                      // "options", "manifest", ...
};

// A marker the caller computes as the midpoint of two markers of the file.
struct VirtualMarker {
  std::string name, a, b;
};

struct MarkerChoice {
  std::string right_heel, right_toe, left_heel, left_toe;
  std::string right_heel_source, right_toe_source, left_heel_source, left_toe_source;
  std::vector<std::string> pelvis;  // may be empty when pelvis markers are not needed
  std::string pelvis_source;
  std::vector<VirtualMarker> virtual_markers;  // toe = metatarsal midpoint, when there is no toe marker
  std::vector<std::string> notes;   // where each name came from
};

// Requests are applied in order (earlier wins per name); names still unset are recognised from
// `available`. Every chosen name must be in `available` (or be a virtual marker of the choice).
// need_pelvis: throw if no pelvis marker can be found.
MarkerChoice ChooseMarkers(const std::vector<std::string>& available, const std::vector<MarkerRequest>& requests,
                           bool need_pelvis, const std::string& file);

}  // namespace forcebot::mocap
