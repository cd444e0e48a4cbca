// ExifView: the exposure getters of Exif.h over ExifData, with their fallbacks.
#include <vw/Camera/Exif.h>

#include <vw/Core/Exception.h>

#include <cmath>
#include <limits>

namespace vw {
namespace camera {

namespace {
// EXIF 2.2 / 2.3 tag numbers.
constexpr uint16_t kMake = 0x010F, kModel = 0x0110, kDateTime = 0x0132;
constexpr uint16_t kExposureTime = 0x829A, kFNumber = 0x829D, kIsoSpeedRatings = 0x8827;
constexpr uint16_t kStandardOutputSensitivity = 0x8831, kRecommendedExposureIndex = 0x8832, kIsoSpeed = 0x8833;
constexpr uint16_t kDateTimeOriginal = 0x9003, kDateTimeDigitized = 0x9004;
constexpr uint16_t kShutterSpeedValue = 0x9201, kApertureValue = 0x9202, kFocalLength = 0x920A;
constexpr uint16_t kExposureIndex = 0xA215;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
} // namespace

bool ExifView::load_exif(std::string const& filename) {
  m_filename = filename;
  m_loaded = false;
  m_loaded = read_exif_file(filename, m_data);
  return m_loaded;
}

bool ExifView::load_exif(void const* bytes, std::size_t size, std::string const& name) {
  m_filename = name;
  m_loaded = false;
  m_loaded = read_exif_bytes(bytes, size, name, m_data);
  return m_loaded;
}

double ExifView::first_number(std::initializer_list<uint16_t> tags, bool positive) const {
  for (uint16_t tag : tags) {
    ExifValue const* v = m_data.find(tag);
    if (!v || !v->is_numeric() || v->count() == 0) continue;
    double const x = v->number(0);
    if (std::isfinite(x) && (!positive || x > 0)) return x;
  }
  return kNaN;
}

void ExifView::not_found(char const* what) const {
  vw_throw(NotFoundErr() << "no " << what << " in the EXIF data of \"" << m_filename << "\"");
}

double ExifView::get_f_number() const {
  double n = first_number({kFNumber}, true);
  if (std::isnan(n)) {
    double const av = first_number({kApertureValue}, false);
    n = std::isnan(av) ? kNaN : std::pow(2.0, av / 2);  // Av = 2 log2 N
  }
  if (std::isnan(n)) not_found("f-number (FNumber or ApertureValue)");
  return n;
}

double ExifView::get_exposure_time() const {
  double t = first_number({kExposureTime}, true);
  if (std::isnan(t)) {
    double const tv = first_number({kShutterSpeedValue}, false);
    t = std::isnan(tv) ? kNaN : std::pow(2.0, -tv);  // Tv = -log2 t
  }
  if (std::isnan(t)) not_found("exposure time (ExposureTime or ShutterSpeedValue)");
  return t;
}

double ExifView::get_iso() const {
  double const iso = first_number({kIsoSpeedRatings}, true);
  if (!std::isnan(iso) && iso != 65535) return iso;
  // Absent, or EXIF 2.3's "65535 or more": the sensitivity tags that state it exactly.
  double const other =
      first_number({kIsoSpeed, kRecommendedExposureIndex, kStandardOutputSensitivity, kExposureIndex}, true);
  if (!std::isnan(other)) return other;
  if (!std::isnan(iso)) return iso;
  not_found("ISO speed (ISOSpeedRatings, ISOSpeed, RecommendedExposureIndex, StandardOutputSensitivity or "
            "ExposureIndex)");
}

double ExifView::get_focal_length() const {
  double const f = first_number({kFocalLength}, true);
  if (std::isnan(f)) not_found("focal length (FocalLength)");
  return f;
}

double ExifView::get_aperture_value() const {
  double const av = first_number({kApertureValue}, false);
  if (!std::isnan(av)) return av;
  return 2 * std::log2(get_f_number());
}

double ExifView::get_time_value() const {
  double const tv = first_number({kShutterSpeedValue}, false);
  if (!std::isnan(tv)) return tv;
  return -std::log2(get_exposure_time());
}

double ExifView::get_film_speed_value() const { return std::log2(get_iso() / 3.125); }

double ExifView::get_exposure_value() const { return get_aperture_value() + get_time_value(); }

double ExifView::get_brightness_value() const { return get_exposure_value() - get_film_speed_value(); }

std::string ExifView::text(std::initializer_list<uint16_t> tags, char const* what) const {
  for (uint16_t tag : tags)
    if (ExifValue const* v = m_data.find(tag); v && v->type() == ExifType::Ascii)
      if (std::string s = v->text(); !s.empty()) return s;
  not_found(what);
}

std::string ExifView::get_make() const { return text({kMake}, "camera make (Make)"); }
std::string ExifView::get_model() const { return text({kModel}, "camera model (Model)"); }
std::string ExifView::get_date_time() const {
  return text({kDateTimeOriginal, kDateTimeDigitized, kDateTime},
              "date (DateTimeOriginal, DateTimeDigitized or DateTime)");
}

} // namespace camera
} // namespace vw
