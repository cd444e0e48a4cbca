// Fuzz target of the EXIF reader (src/vw/Camera/ExifData.h, Exif.h). Any bytes, parsed
// (1) as a TIFF-structured EXIF block in memory, (2) as a whole file's bytes in memory (a
// JPEG or TIFF when they start like one) through ExifView::load_exif, and (3) wrapped in a
// JPEG APP1 "Exif" segment and loaded likewise, either load or give vw::IOErr; every value of every entry decodes,
// within the documented limits; the getters return a value or vw::NotFoundErr. Anything else
// (a crash, another exception, a sanitizer report, a hang) is a finding.
#include <vw/Camera/Exif.h>
#include <vw/Core/Exception.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace vw::camera;

void check(bool condition) {
  if (!condition) std::abort();
}

void check_data(ExifData const& d) {
  check(d.entries().size() <= ExifData::max_total_entries);
  for (auto const& [key, v] : d.entries()) {
    std::size_t const s = exif_type_size(uint16_t(v.type()));
    check(s > 0);
    check(v.bytes().size() == std::size_t(v.count()) * s);
    check(v.bytes().size() <= ExifData::max_value_bytes);
    check(d.find(key.first, key.second) == &v);
    if (v.type() == ExifType::Ascii) {
      (void)v.text();
      continue;
    }
    for (uint32_t i = 0; i < v.count() && i < 64; ++i) (void)v.number(i);
    if (v.type() == ExifType::Rational || v.type() == ExifType::SRational)
      if (v.count() > 0) (void)v.rational(v.count() - 1);
  }
}

template <class F> void getter(F f) {
  try {
    f();
  } catch (vw::NotFoundErr const&) {
  }
}

void load(uint8_t const* bytes, std::size_t size) {
  ExifView v;
  try {
    bool const has = v.load_exif(bytes, size, "fuzz input");
    check(has == v.has_exif());
  } catch (vw::IOErr const&) {
    check(v.data().empty());
    return;
  }
  check_data(v.data());
  getter([&] { (void)v.get_f_number(); });
  getter([&] { (void)v.get_exposure_time(); });
  getter([&] { (void)v.get_iso(); });
  getter([&] { (void)v.get_focal_length(); });
  getter([&] { (void)v.get_brightness_value(); });
  getter([&] { (void)v.get_make(); });
  getter([&] { (void)v.get_model(); });
  getter([&] { (void)v.get_date_time(); });
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ExifData d;
  try {
    d.parse(data, size, "fuzz input");
    check_data(d);
  } catch (vw::IOErr const&) {
    check(d.empty());
  }
  load(data, size);
  if (size + 8 <= 0xFFFF) {
    std::vector<uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE1, uint8_t((size + 8) >> 8), uint8_t(size + 8),
                                 'E',  'x',  'i',  'f',  0,    0};
    jpeg.insert(jpeg.end(), data, data + size);
    for (uint8_t b : {0xFF, 0xDA, 0x00, 0x02, 0xFF, 0xD9}) jpeg.push_back(b);
    load(jpeg.data(), jpeg.size());
  }
  return 0;
}
