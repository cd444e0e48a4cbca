// Internal: reading and writing JPL's camera model text files (.cahv, .cahvor, .cahvore),
// shared by CAHVModel, CAHVORModel and CAHVOREModel. Not part of the public API (not in <vw/Camera.h>).
//
// The format is one "Key = values" entry per line, as JPL's tools write it:
//
//   Dimensions = 1024 1024            (optional, ignored)
//   Model = CAHVOR = perspective, distortion   (optional, text, ignored)
//   C = 0.1 0.2 1.5
//   A = ...  H = ...  V = ...  (O = ...  R = ...  (E = ...  T = 1|2|3  P = ...))
//   S =                                (optional covariance: the rows of numbers after it
//     1 0 0 ...                         are skipped)
//   Hs = ...  Hc = ...  Vs = ...  Vc = ...  Theta = ...   (optional derived values, ignored)
//
// '#' starts a comment; blank lines are skipped. Keys are case-sensitive. Unknown keys are
// accepted and ignored. Errors (ArgumentErr) name the file and the line.
#ifndef VW_CAMERA_CAHVFILE_H
#define VW_CAMERA_CAHVFILE_H

#include <vw/Camera/CAHVModel.h>
#include <vw/Math/Vector.h>

#include <functional>

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace vw::camera::detail {

/// The numbers of one "Key = values" line and its line number (1-based).
struct CmodEntry {
  std::vector<double> values;
  int line = 0;
  bool numeric = true;  ///< false when the value is text (e.g. "Model = CAHV = ...")
};

/// The entries of a JPL camera model file, by key. IOErr when it cannot be read, ArgumentErr
/// (with file and line) for a line that is neither an entry nor a row of numbers after an
/// entry, a key given twice, or a non-finite number. Keys listed in `numeric_keys` must have
/// only numbers as their value.
class CmodFile {
public:
  CmodFile(std::string const& filename, std::vector<std::string> const& numeric_keys);

  bool has(std::string const& key) const { return m_entries.count(key) != 0; }
  /// The 3-vector stored under `key`; ArgumentErr when it is missing or has not 3 values.
  Vector3 vector3(std::string const& key) const;
  /// The single number stored under `key`; ArgumentErr when it is missing or not 1 value.
  double scalar(std::string const& key) const;
  /// ArgumentErr naming the file (and line of `key`) with `message`.
  [[noreturn]] void fail(std::string const& key, std::string const& message) const;
  std::string const& filename() const { return m_filename; }

private:
  std::string m_filename;
  std::map<std::string, CmodEntry> m_entries;
};

/// Writes "key = x y z" with round-trip precision.
void write_cmod_vector(std::ostream& os, char const* key, Vector3 const& v);
/// Writes "key = x" with round-trip precision.
void write_cmod_scalar(std::ostream& os, char const* key, double x);

/// Writes a whole camera model file: a comment naming `model`, "Model = <model> = <kind>",
/// the CAHV vectors of `linear`, what `extra` writes (the O, R, E ... lines), then the
/// derived Hs Hc Vs Vc of `linear`. IOErr naming the file when it cannot be written.
void write_cmod_file(std::string const& filename, char const* model, char const* kind,
                     CAHVModel const& linear, std::function<void(std::ostream&)> const& extra = {});

/// Throws the PointToPixelErr / PixelToRayErr of the CAHV family (kept out of line so that
/// the inline projections stay small).
[[noreturn]] void throw_point_behind(char const* model, Vector3 const& point, double depth);

} // namespace vw::camera::detail

#endif // VW_CAMERA_CAHVFILE_H
