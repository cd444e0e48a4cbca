// Exposure data from a photograph's EXIF block (guide section 7.4.2), for radiometric work
// such as HDR merging: JPEG and TIFF files, either byte order.
//
//   ExifView view;
//   if (view.load_exif("img.jpg")) {
//     double f = view.get_f_number();          // NotFoundErr if the camera did not say
//     double t = view.get_exposure_time();     // seconds
//     double bv = view.get_brightness_value(); // APEX Bv = Av + Tv - Sv
//   }
//
// The standard is redundant, so each getter falls back between the tags that carry the same
// quantity, in this order (tags by EXIF 2.2/2.3 name and number):
//   f-number        FNumber 0x829D; else 2^(ApertureValue / 2) (ApertureValue 0x9202)
//   exposure time   ExposureTime 0x829A; else 2^-ShutterSpeedValue (0x9201)
//   ISO             ISOSpeedRatings 0x8827 (the first value); when absent, 0 or 65535 (EXIF
//                   2.3: "65535 or more"), ISOSpeed 0x8833, RecommendedExposureIndex 0x8832,
//                   StandardOutputSensitivity 0x8831, then ExposureIndex 0xA215; a 65535 of
//                   0x8827 is returned as such when none of those is there
//   focal length    FocalLength 0x920A (mm)
//   Av              ApertureValue; else 2 log2(f-number)
//   Tv              ShutterSpeedValue; else -log2(exposure time)
//   Sv              log2(ISO / 3.125)   (APEX speed value: ISO 100 is Sv 5)
//   Ev              Av + Tv             (get_exposure_value)
//   Bv              Av + Tv - Sv        (get_brightness_value; the camera's own BrightnessValue
//                                        tag 0x9203, a metered estimate, is in data())
// A value that is missing, a rational with a zero denominator, or a non-positive f-number,
// time, ISO or focal length counts as absent. When no tag gives a value the getter throws
// vw::NotFoundErr naming the file and the tags looked for. Tags are looked up in the Exif
// IFD, then IFD0 (where TIFF and DNG writers sometimes put them). The text getters return
// the string without trailing NULs and spaces; the date is DateTimeOriginal 0x9003, else
// DateTimeDigitized 0x9004, else DateTime 0x0132, as "YYYY:MM:DD HH:MM:SS".
#ifndef VW_CAMERA_EXIF_H
#define VW_CAMERA_EXIF_H

#include <vw/Camera/ExifData.h>

#include <cstdint>
#include <initializer_list>
#include <string>

namespace vw {
namespace camera {

class ExifView {
public:
  ExifView() = default;
  /// Loads the file's EXIF data (see load_exif); has_exif() tells whether there was any.
  explicit ExifView(std::string const& filename) { load_exif(filename); }

  /// Reads the EXIF block of a JPEG or TIFF file, replacing what was held. False when the
  /// file has none (see read_exif_file in ExifData.h); IOErr when it cannot be read or its
  /// EXIF block is malformed as a whole (one bad entry is skipped; data().warnings()).
  bool load_exif(std::string const& filename);
  /// The same from a whole file's bytes in memory, named `name` (filename() then).
  bool load_exif(void const* bytes, std::size_t size, std::string const& name);
  bool has_exif() const { return m_loaded; }
  std::string const& filename() const { return m_filename; }
  /// Every tag read, for generic queries.
  ExifData const& data() const { return m_data; }

  double get_f_number() const;
  double get_exposure_time() const;  ///< seconds
  double get_iso() const;
  double get_focal_length() const;   ///< millimetres
  double get_aperture_value() const; ///< APEX Av
  double get_time_value() const;     ///< APEX Tv
  double get_film_speed_value() const;  ///< APEX Sv
  double get_exposure_value() const;    ///< Av + Tv
  double get_brightness_value() const;  ///< Av + Tv - Sv

  std::string get_make() const;
  std::string get_model() const;
  std::string get_date_time() const;

private:
  /// The first usable (finite, and positive when `positive`) value of the first of `tags`
  /// found, or NaN.
  double first_number(std::initializer_list<uint16_t> tags, bool positive) const;
  [[noreturn]] void not_found(char const* what) const;
  std::string text(std::initializer_list<uint16_t> tags, char const* what) const;

  ExifData m_data;
  std::string m_filename;
  bool m_loaded = false;
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_EXIF_H
