#pragma once
// Implemented in src/io/personalise.cpp.
//
// Personalised OpenSim models: each mapped muscle's max_isometric_force from a subject's muscle
// volume (bsfit --labels --json), by the physiological cross-sectional area of Sacks & Roy (1982),
//   PCSA = V cos(alpha) / L_opt,   F_max = PCSA x specific tension,
// with the model's own optimal_fiber_length L_opt and pennation_angle_at_optimal alpha. A label
// mapped to several model muscles (gluteus maximus to glut_max1..3) gives each the share of its
// volume that the muscle's original force has of their sum. The map is a CSV file
// (docs/formats/muscle-maps.md, data/maps/).
#include <bsolid/io/osim.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace bsolid::io {

/// PCSA in m^2 of a muscle of volume `volume` m^3, pennation `pennation` rad and optimal fibre
/// length `optimal_fibre_length` m (Sacks & Roy 1982).
inline double pcsa(double volume, double pennation, double optimal_fibre_length) {
  return volume * std::cos(pennation) / optimal_fibre_length;
}

/// The maximum isometric force in N of a PCSA in m^2 at `specific_tension` N/cm^2.
inline double max_isometric_force(double pcsa_m2, double specific_tension) {
  return pcsa_m2 * 1e4 * specific_tension;
}

/// The shares of one label's volume for the muscles it is mapped to: each muscle's original force
/// over their sum (all 1 / n when every force is 0 would hide a broken model: the caller refuses
/// that). Returns an empty vector when the sum is not positive.
inline std::vector<double> volume_shares(const std::vector<double>& original_forces) {
  double sum = 0;
  for (double f : original_forces) sum += f;
  if (!(sum > 0)) return {};
  std::vector<double> out;
  for (double f : original_forces) out.push_back(f / sum);
  return out;
}

/// A label name in the form the map matches: lower case, every run of characters other than
/// letters and digits one '_', none at the ends ("Autochthon, left" -> "autochthon_left").
std::string normalise_label_name(const std::string& name);

/// The side a label name gives, and the name without it: a token "left" or "right" anywhere, or
/// "l" or "r" first or last ("left_erector_spinae" -> {'l', "erector_spinae"},
/// "iliopsoas_right" -> {'r', "iliopsoas"}); side 0 and the normalised name when there is none.
struct LabelSide {
  char side = 0;  ///< 'l', 'r' or 0
  std::string base;
};
LabelSide label_side(const std::string& name);

/// One row of a muscle map: a label name (normalised, its side removed when it named one) and a
/// model muscle (its side suffix, _r or _l, added from the label's side).
struct MuscleMapRow {
  std::string label, muscle;
  int line = 0;  ///< in the file, from 1
};

struct MuscleMap {
  std::string file;
  std::vector<MuscleMapRow> rows;
};

/// Reads a map CSV: '#' comments and blank lines skipped, a header "label,muscle", then one
/// "LABEL,MUSCLE" row a line. Throws DataError(file, "line N", what is wrong) for a missing
/// header, a row without exactly two fields, an empty field, a muscle name with a comma or space,
/// the same row twice, or a muscle already mapped from another label.
MuscleMap read_muscle_map(const std::filesystem::path& path);

/// A label as bsfit --labels --json reports it.
struct FittedLabel {
  long long label = 0;
  std::string name, status, why;  ///< status: fitted, refused or skipped
  double volume = 0;              ///< m^3 (fitted only)
  bool cut_by_field_of_view = false;
};

/// The labels of a bsfit --labels --json report, volumes converted from its units to m^3. Throws
/// DataError naming the file and JSON path for a file that is no such report.
std::vector<FittedLabel> read_fitted_labels(const std::filesystem::path& path);

/// A muscle whose force was set.
struct PersonalisedMuscle {
  std::string muscle, label;  ///< the model muscle and the label name as the fit gives it
  double label_volume = 0;    ///< the label's whole volume, m^3
  double share = 1;           ///< of the label's volume, by original force
  double volume = 0;          ///< label_volume x share, m^3
  double optimal_fiber_length = 0, pennation_angle_at_optimal = 0;  ///< the model's, m and rad
  double pcsa = 0;                                                  ///< m^2
  double old_force = 0, new_force = 0;                              ///< N
  bool cut_by_field_of_view = false;  ///< the label's volume is only the part in view
};

/// A model muscle left as it was, and why.
struct UnchangedMuscle {
  std::string muscle, why;
};

/// A label of the fit that set no force, and why (not in the map, refused, no such muscle side).
struct UnusedLabel {
  std::string label, why;
};

struct Personalisation {
  double specific_tension = 60;  ///< N/cm^2
  std::vector<PersonalisedMuscle> changed;
  std::vector<UnchangedMuscle> unchanged;  ///< every other muscle of the model, in model order
  std::vector<UnusedLabel> unused_labels;
  std::vector<std::string> notes;
  /// New forces by muscle name, for write_osim_forces.
  std::map<std::string, double> forces() const;
};

/// Applies `map` to the fitted labels. Throws DataError naming the map file and line for a row
/// whose muscle is not in the model (as written, nor with _r or _l), and naming the model for a
/// mapped muscle without a finite positive optimal_fiber_length, a label whose muscles' original
/// forces do not sum to a positive number, or a pennation that is not below 90 degrees. A model
/// muscle without pennation_angle_at_optimal takes OpenSim's default, 0.
Personalisation personalise(const OsimModel& model, const MuscleMap& map,
                            const std::vector<FittedLabel>& labels, double specific_tension);

/// Writes a copy of model.file() with the max_isometric_force of each muscle in `forces` set (the
/// element added when absent), every other element, attribute and comment kept as it was, to
/// `out`, all or nothing. Throws Error for a name that is not a muscle of the model.
void write_osim_forces(const OsimModel& model, const std::map<std::string, double>& forces,
                       const std::filesystem::path& out);

}  // namespace bsolid::io
