// The GDAL driver. Every call into GDAL runs under a GdalErrorCapture, which installs a
// handler (GDAL's handler stack is per thread) that keeps GDAL's messages instead of printing
// them; a failed call becomes an IOErr (ArgumentErr for what the caller asked wrongly)
// naming the file and carrying GDAL's message.
#include <vw/FileIO/DiskImageResourceGDAL.h>
#include <vw/FileIO/detail/ScopeFail.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <gdal.h>
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <vector>

namespace vw {
namespace {

// Records GDAL's messages for the calls made while it lives (on this thread).
class GdalErrorCapture {
public:
  GdalErrorCapture() {
    CPLPushErrorHandlerEx(&GdalErrorCapture::handler, this);
    CPLErrorReset();
  }
  ~GdalErrorCapture() { CPLPopErrorHandler(); }
  GdalErrorCapture(GdalErrorCapture const&) = delete;
  GdalErrorCapture& operator=(GdalErrorCapture const&) = delete;

  bool failed() const { return m_failed; }
  /// The last error's message, else the last warning's, else `fallback`.
  std::string reason(char const* fallback = "unknown GDAL error") const {
    if (!m_error.empty()) return m_error;
    if (!m_warning.empty()) return m_warning;
    return fallback;
  }

private:
  static void CPL_STDCALL handler(CPLErr level, CPLErrorNum, char const* msg) {
    auto* self = static_cast<GdalErrorCapture*>(CPLGetErrorHandlerUserData());
    if (!self) return;
    std::string text = msg ? msg : "";
    if (level >= CE_Failure) {
      self->m_failed = true;
      self->m_error = std::move(text);
    } else if (level == CE_Warning) {
      self->m_warning = std::move(text);
    }
  }
  bool m_failed = false;
  std::string m_error, m_warning;
};

// Sets a GDAL configuration option for this thread while it lives.
class ScopedConfigOption {
public:
  ScopedConfigOption(char const* key, char const* value) : m_key(key) {
    if (char const* old = CPLGetThreadLocalConfigOption(key, nullptr)) m_old = old;
    CPLSetThreadLocalConfigOption(key, value);
  }
  ~ScopedConfigOption() { CPLSetThreadLocalConfigOption(m_key, m_old ? m_old->c_str() : nullptr); }
  ScopedConfigOption(ScopedConfigOption const&) = delete;
  ScopedConfigOption& operator=(ScopedConfigOption const&) = delete;

private:
  char const* m_key;
  std::optional<std::string> m_old;
};

void gdal_init() {
  static std::once_flag once;
  std::call_once(once, [] {
    GdalErrorCapture capture;
    GDALAllRegister();
  });
}

void close_dataset(GDALDatasetH ds) {
  if (!ds) return;
  GdalErrorCapture capture;
  GDALClose(ds);
}

GDALDatasetH open_dataset(std::string const& filename) {
  gdal_init();
  GdalErrorCapture capture;
  GDALDatasetH ds = GDALOpenEx(filename.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR,
                               nullptr, nullptr, nullptr);
  if (!ds)
    vw_throw(IOErr() << "Unable to open \"" << filename << "\" with GDAL: "
                     << capture.reason("not a raster format GDAL recognizes"));
  return ds;
}

// The channel type of GDAL data (UNKNOWN for complex and unknown types).
ChannelTypeEnum channel_of(GDALDataType t, bool signed_byte) {
  switch (t) {
    case GDT_Byte: return signed_byte ? VW_CHANNEL_INT8 : VW_CHANNEL_UINT8;
#if GDAL_VERSION_NUM >= 3070000
    case GDT_Int8: return VW_CHANNEL_INT8;
#endif
    case GDT_UInt16: return VW_CHANNEL_UINT16;
    case GDT_Int16: return VW_CHANNEL_INT16;
    case GDT_UInt32: return VW_CHANNEL_UINT32;
    case GDT_Int32: return VW_CHANNEL_INT32;
#if GDAL_VERSION_NUM >= 3050000
    case GDT_UInt64: return VW_CHANNEL_UINT64;
    case GDT_Int64: return VW_CHANNEL_INT64;
#endif
    case GDT_Float32: return VW_CHANNEL_FLOAT32;
    case GDT_Float64: return VW_CHANNEL_FLOAT64;
    default: return VW_CHANNEL_UNKNOWN;
  }
}

// The GDAL type holding a channel type's bits (int8 as Byte before GDAL 3.7).
GDALDataType gdal_type_of(ChannelTypeEnum c) {
  switch (c) {
#if GDAL_VERSION_NUM >= 3070000
    case VW_CHANNEL_INT8: return GDT_Int8;
#else
    case VW_CHANNEL_INT8: return GDT_Byte;
#endif
    case VW_CHANNEL_UINT8: return GDT_Byte;
    case VW_CHANNEL_UINT16: return GDT_UInt16;
    case VW_CHANNEL_INT16: return GDT_Int16;
    case VW_CHANNEL_UINT32: return GDT_UInt32;
    case VW_CHANNEL_INT32: return GDT_Int32;
#if GDAL_VERSION_NUM >= 3050000
    case VW_CHANNEL_UINT64: return GDT_UInt64;
    case VW_CHANNEL_INT64: return GDT_Int64;
#endif
    case VW_CHANNEL_FLOAT32: return GDT_Float32;
    case VW_CHANNEL_FLOAT64: return GDT_Float64;
    default: return GDT_Unknown;
  }
}

// The extensions given to GDAL and the GDAL drivers that read them (the first present one
// that can write is used for create()). Extensions of the native drivers are not here.
struct ExtensionDrivers {
  char const* extension;
  std::vector<char const*> drivers;
};
std::vector<ExtensionDrivers> const& extension_table() {
  static std::vector<ExtensionDrivers> const table = {
      {"vrt", {"VRT"}},          {"ntf", {"NITF"}},           {"nitf", {"NITF"}},
      {"dem", {"USGSDEM"}},      {"dt0", {"DTED"}},           {"dt1", {"DTED"}},
      {"dt2", {"DTED"}},         {"ppm", {"PNM"}},            {"pgm", {"PNM"}},
      {"pnm", {"PNM"}},          {"bmp", {"BMP"}},            {"gif", {"GIF", "BIGGIF"}},
      {"jp2", {"JP2OpenJPEG"}},  {"j2k", {"JP2OpenJPEG"}},    {"hgt", {"SRTMHGT"}},
      {"grd", {"GSAG", "GSBG", "GS7BG", "NWT_GRD"}},          {"asc", {"AAIGrid"}},
      {"nc", {"netCDF"}},        {"fits", {"FITS"}},          {"fit", {"FITS"}},
      {"cub", {"ISIS3"}},        {"xpm", {"XPM"}},            {"tga", {"TGA"}},
      {"webp", {"WEBP"}},        {"sgi", {"SGI"}},            {"bt", {"BT"}},
      {"ers", {"ERS"}},          {"rst", {"RST"}},            {"sdat", {"SAGA"}},
      {"gpkg", {"GPKG"}},        {"hf2", {"HF2"}},            {"gtx", {"GTX"}},
      {"grib", {"GRIB"}},        {"grb", {"GRIB"}},           {"grb2", {"GRIB"}},
      {"bil", {"EHdr"}},         {"pix", {"PCIDSK"}},         {"mrf", {"MRF"}},
      {"lan", {"LAN"}},          {"ter", {"Terragen"}},       {"kro", {"KRO"}},
      {"heic", {"HEIF"}},        {"heif", {"HEIF"}},
  };
  return table;
}

std::string lower_extension(std::string const& filename) {
  std::string ext = std::filesystem::path(filename).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(ext.begin());
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool driver_can_write(GDALDriverH d, bool* via_copy) {
  bool const create = GDALGetMetadataItem(d, GDAL_DCAP_CREATE, nullptr) != nullptr;
  bool const copy = GDALGetMetadataItem(d, GDAL_DCAP_CREATECOPY, nullptr) != nullptr;
  if (via_copy) *via_copy = !create && copy;
  return create || copy;
}

// The driver create() uses for filename: the extension's (when it can write), else GTiff.
std::string driver_for_new_file(std::string const& filename) {
  std::string const ext = lower_extension(filename);
  for (auto const& e : extension_table()) {
    if (ext != e.extension) continue;
    for (char const* name : e.drivers) {
      GDALDriverH d = GDALGetDriverByName(name);
      if (d && std::strcmp(name, "VRT") != 0 && driver_can_write(d, nullptr)) return name;
    }
    return e.drivers.front();  // present for reading only: the constructor says so
  }
  return "GTiff";
}

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// GDAL's raw-layout drivers read past the end of a short file as zeros. For them, the files
// of the dataset must together hold at least the pixel data, or the file is truncated.
void check_raw_file_size(GDALDatasetH ds, std::string const& filename, char const* driver,
                         int bands, GDALDataType type) {
  static char const* const raw[] = {"PNM", "ENVI", "EHdr", "GenBin", "ISCE", "BT", "MFF", "PAux",
                                    "LAN", "SRTMHGT", "GTX", "KRO", "ROI_PAC", "RRASTER", "SAGA",
                                    "RST", "GSBG", "GS7BG", "ISIS2"};
  if (std::none_of(std::begin(raw), std::end(raw), [&](char const* d) { return std::strcmp(d, driver) == 0; }))
    return;
  uint64 const need = uint64(GDALGetRasterXSize(ds)) * uint64(GDALGetRasterYSize(ds)) * uint64(bands) *
                      uint64(GDALGetDataTypeSizeBytes(type));
  uint64 have = 0;
  char** files = GDALGetFileList(ds);
  for (char** f = files; f && *f; ++f) {
    VSIStatBufL st;
    if (VSIStatL(*f, &st) == 0) have += uint64(st.st_size);
  }
  CSLDestroy(files);
  if (have < need)
    vw_throw(IOErr() << "GDAL file \"" << filename << "\" is truncated: its " << driver
                     << " raster needs " << need << " bytes, the file has " << have);
}

bool check_bbox(BBox2i const& bbox, int32 cols, int32 rows) {
  return bbox.min()(0) >= 0 && bbox.min()(1) >= 0 && bbox.width() >= 0 && bbox.height() >= 0 &&
         bbox.max()(0) <= cols && bbox.max()(1) <= rows;
}

} // namespace

struct DiskImageResourceGDAL::Impl {
  std::string filename;
  int bands = 0;
  GDALDataType type = GDT_Unknown;  // the type data is transferred as
  Vector2i block{0, 0};

  // Reading: a palette to expand (one RGBA entry per index), and the pool of handles.
  bool palette = false;
  std::vector<std::array<uint8, 4>> table;
  std::mutex mutex;
  std::condition_variable available;
  std::vector<GDALDatasetH> idle;
  int open_handles = 0;

  // Writing: the dataset blocks go to (the file's, or a MEM one copied to the file at the end).
  std::unique_ptr<AtomicFileWriter> out;
  GDALDatasetH wds = nullptr;
  GDALDriverH wdriver = nullptr;
  bool via_copy = false, committed = false, failed = false;
  uint64 written = 0;
  std::vector<std::string> copy_options;

  ~Impl() {
    for (GDALDatasetH ds : idle) close_dataset(ds);
    if (wds) {
      ScopedConfigOption pam("GDAL_PAM_ENABLED", "NO");
      close_dataset(wds);
    }
  }

  GDALDatasetH acquire() {
    std::unique_lock lock(mutex);
    for (;;) {
      if (!idle.empty()) {
        GDALDatasetH ds = idle.back();
        idle.pop_back();
        return ds;
      }
      if (open_handles < DiskImageResourceGDAL::max_handles) {
        ++open_handles;
        lock.unlock();
        detail::ScopeFail undo([&] {
          lock.lock();
          --open_handles;
          available.notify_one();
        });
        return open_dataset(filename);
      }
      available.wait(lock);
    }
  }
  void release(GDALDatasetH ds) {
    {
      std::lock_guard lock(mutex);
      idle.push_back(ds);
    }
    available.notify_one();
  }
};

namespace {

// A dataset handle borrowed from the pool for one read.
class Lease {
public:
  explicit Lease(DiskImageResourceGDAL::Impl& impl) : m_impl(impl), m_ds(impl.acquire()) {}
  ~Lease() { m_impl.release(m_ds); }
  Lease(Lease const&) = delete;
  Lease& operator=(Lease const&) = delete;
  GDALDatasetH get() const { return m_ds; }

private:
  DiskImageResourceGDAL::Impl& m_impl;
  GDALDatasetH m_ds;
};

// GDAL's RasterIO on bands 1..bands of the window (x, y, w, h) with the given byte spacings.
void raster_io(GDALDatasetH ds, GDALRWFlag rw, std::string const& filename, int x, int y, int w,
               int h, void* data, GDALDataType type, int bands, GSpacing pixel, GSpacing line,
               GSpacing band) {
  GdalErrorCapture capture;
  CPLErr const err = GDALDatasetRasterIOEx(ds, rw, x, y, w, h, data, w, h, type, bands, nullptr,
                                           pixel, line, band, nullptr);
  if (err != CE_None || capture.failed())
    vw_throw(IOErr() << "GDAL error " << (rw == GF_Read ? "reading" : "writing") << " \""
                     << filename << "\": " << capture.reason());
}

GdalGeoInfo read_geo_info(GDALDatasetH ds, int bands) {
  GdalErrorCapture capture;
  GdalGeoInfo geo;
  double gt[6];
  if (GDALGetGeoTransform(ds, gt) == CE_None) {
    geo.has_geotransform = true;
    std::copy(gt, gt + 6, geo.geotransform.begin());
  }
  if (char const* wkt = GDALGetProjectionRef(ds)) geo.projection_wkt = wkt;
  if (!geo.projection_wkt.empty()) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    char* text = const_cast<char*>(geo.projection_wkt.c_str());
    char* proj = nullptr;
    if (OSRImportFromWkt(srs, &text) == OGRERR_NONE && OSRExportToProj4(srs, &proj) == OGRERR_NONE &&
        proj)
      geo.proj4 = proj;
    CPLFree(proj);
    OSRDestroySpatialReference(srs);
  }
  for (int b = 1; b <= bands; ++b) {
    int has = 0;
    double const v = GDALGetRasterNoDataValue(GDALGetRasterBand(ds, b), &has);
    geo.nodata.push_back(has ? std::optional<double>(v) : std::nullopt);
  }
  int const n = GDALGetGCPCount(ds);
  GDAL_GCP const* gcps = GDALGetGCPs(ds);
  for (int i = 0; gcps && i < n; ++i) {
    GdalGCP g;
    g.id = gcps[i].pszId ? gcps[i].pszId : "";
    g.info = gcps[i].pszInfo ? gcps[i].pszInfo : "";
    g.pixel = gcps[i].dfGCPPixel;
    g.line = gcps[i].dfGCPLine;
    g.x = gcps[i].dfGCPX;
    g.y = gcps[i].dfGCPY;
    g.z = gcps[i].dfGCPZ;
    geo.gcps.push_back(std::move(g));
  }
  if (n > 0)
    if (char const* wkt = GDALGetGCPProjection(ds)) geo.gcp_projection_wkt = wkt;
  return geo;
}

} // namespace

DiskImageResourceGDAL::DiskImageResourceGDAL(std::string const& filename)
    : DiskImageResource(filename), m_impl(std::make_unique<Impl>()) {
  m_impl->filename = filename;
  GDALDatasetH ds = open_dataset(filename);
  m_impl->idle.push_back(ds);  // owned by the pool from here on
  m_impl->open_handles = 1;

  GdalErrorCapture capture;
  m_driver_name = GDALGetDriverShortName(GDALGetDatasetDriver(ds));
  int const cols = GDALGetRasterXSize(ds), rows = GDALGetRasterYSize(ds);
  int const bands = GDALGetRasterCount(ds);
  if (bands <= 0) {
    std::string hint;
    if (char const* sub = GDALGetMetadataItem(ds, "SUBDATASET_1_NAME", "SUBDATASETS"))
      hint = std::string(" (it has subdatasets, such as \"") + sub + "\")";
    vw_throw(IOErr() << "GDAL file \"" << filename << "\" has no raster bands" << hint);
  }
  if (cols <= 0 || rows <= 0)
    vw_throw(IOErr() << "GDAL file \"" << filename << "\" has an empty " << cols << "x" << rows
                     << " raster");
  m_impl->bands = bands;

  GDALRasterBandH band1 = GDALGetRasterBand(ds, 1);
  GDALDataType type = GDALGetRasterDataType(band1);
  for (int b = 2; b <= bands; ++b) type = GDALDataTypeUnion(type, GDALGetRasterDataType(GDALGetRasterBand(ds, b)));
  char const* pixeltype = GDALGetMetadataItem(band1, "PIXELTYPE", "IMAGE_STRUCTURE");
  bool const signed_byte = type == GDT_Byte && pixeltype && std::strcmp(pixeltype, "SIGNEDBYTE") == 0;
  ChannelTypeEnum const channel = channel_of(type, signed_byte);
  if (channel == VW_CHANNEL_UNKNOWN)
    vw_throw(IOErr() << "GDAL file \"" << filename << "\": unsupported data type "
                     << GDALGetDataTypeName(type)
                     << (GDALDataTypeIsComplex(type) ? " (complex data)" : ""));
  m_impl->type = type;
  check_raw_file_size(ds, filename, m_driver_name.c_str(), bands, type);

  auto is_alpha = [&](int b) {
    return GDALGetRasterColorInterpretation(GDALGetRasterBand(ds, b)) == GCI_AlphaBand;
  };
  m_format.cols = cols;
  m_format.rows = rows;
  m_format.planes = 1;
  m_format.channel_type = channel;
  GDALColorTableH ct = GDALGetRasterColorTable(band1);
  if (bands == 1 && ct && GDALGetRasterColorInterpretation(band1) == GCI_PaletteIndex &&
      GDALGetPaletteInterpretation(ct) == GPI_RGB && (type == GDT_Byte || type == GDT_UInt16)) {
    m_impl->palette = true;
    m_impl->type = GDT_UInt16;  // indices are read as uint16 and looked up
    bool opaque = true;
    int const n = GDALGetColorEntryCount(ct);
    for (int i = 0; i < n; ++i) {
      GDALColorEntry const* e = GDALGetColorEntry(ct, i);
      auto clamp = [](short v) { return uint8(std::clamp<int>(v, 0, 255)); };
      m_impl->table.push_back({clamp(e->c1), clamp(e->c2), clamp(e->c3), clamp(e->c4)});
      opaque = opaque && e->c4 >= 255;
    }
    m_format.pixel_format = opaque ? VW_PIXEL_RGB : VW_PIXEL_RGBA;
    m_format.channel_type = VW_CHANNEL_UINT8;
  } else if (bands == 1) {
    m_format.pixel_format = VW_PIXEL_GRAY;
  } else if (bands == 2 && is_alpha(2)) {
    m_format.pixel_format = VW_PIXEL_GRAYA;
  } else if (bands == 3) {
    m_format.pixel_format = VW_PIXEL_RGB;
  } else if (bands == 4 && is_alpha(4)) {
    m_format.pixel_format = VW_PIXEL_RGBA;
  } else {
    m_format.pixel_format = VW_PIXEL_SCALAR;
    m_format.planes = bands;
  }

  int bx = 0, by = 0;
  GDALGetBlockSize(band1, &bx, &by);
  m_impl->block = Vector2i(bx > 0 ? std::min(bx, cols) : cols, by > 0 ? std::min(by, rows) : rows);
  m_geo = read_geo_info(ds, bands);
  if (!m_geo.nodata.empty()) m_nodata_read = m_geo.nodata[0];  // the first band's
}

DiskImageResourceGDAL::DiskImageResourceGDAL(std::string const& filename, ImageFormat const& format,
                                             ImageWriteOptions const& options,
                                             std::string const& gdal_driver)
    : DiskImageResource(filename), m_impl(std::make_unique<Impl>()) {
  gdal_init();
  m_impl->filename = filename;
  m_driver_name = gdal_driver.empty() ? driver_for_new_file(filename) : gdal_driver;
  auto fail_arg = [&](std::string const& why) {
    vw_throw(ArgumentErr() << "GDAL file \"" << filename << "\" (driver " << m_driver_name
                           << "): " << why);
  };
  GDALDriverH driver = GDALGetDriverByName(m_driver_name.c_str());
  if (!driver) fail_arg("this GDAL has no such driver");
  if (m_driver_name == "VRT" || !driver_can_write(driver, &m_impl->via_copy))
    fail_arg("the driver cannot write files");
  m_impl->wdriver = driver;
  if (format.cols <= 0 || format.rows <= 0 || format.planes <= 0)
    fail_arg("cannot create a " + std::to_string(format.cols) + "x" + std::to_string(format.rows) +
             "x" + std::to_string(format.planes) + " image");

  // Bands.
  m_format = format;
  if (is_generic_pixel_format(format.pixel_format) && format.planes == 1) {
    // Generic pixels (Vector<T,N>): one band per channel, read back as planes.
    m_format.pixel_format = VW_PIXEL_SCALAR;
    m_format.planes = num_channels(format.pixel_format);
  }
  switch (m_format.pixel_format) {
    case VW_PIXEL_SCALAR:
      m_impl->bands = m_format.planes;
      if (m_format.planes == 1) m_format.pixel_format = VW_PIXEL_GRAY;
      break;
    case VW_PIXEL_GRAY: m_impl->bands = 1; break;
    case VW_PIXEL_GRAYA: m_impl->bands = 2; break;
    case VW_PIXEL_RGB: case VW_PIXEL_HSV: case VW_PIXEL_XYZ:
      m_impl->bands = 3;
      m_format.pixel_format = VW_PIXEL_RGB;
      break;
    case VW_PIXEL_RGBA: m_impl->bands = 4; break;
    default: fail_arg(std::string("unsupported pixel format ") + pixel_format_name(format.pixel_format));
  }
  if (m_format.pixel_format != VW_PIXEL_SCALAR && format.planes != 1)
    fail_arg("cannot hold " + std::to_string(format.planes) + " planes of " +
             pixel_format_name(format.pixel_format) + " pixels");

  // Channel type: the requested one if the driver takes it, else uint16 or uint8.
  std::string const types =
      " " + std::string(GDALGetMetadataItem(driver, GDAL_DMD_CREATIONDATATYPES, nullptr)
                            ? GDALGetMetadataItem(driver, GDAL_DMD_CREATIONDATATYPES, nullptr) : "Byte") + " ";
  auto takes = [&](GDALDataType t) {
    return types.find(std::string(" ") + GDALGetDataTypeName(t) + " ") != std::string::npos;
  };
  bool const gtiff = m_driver_name == "GTiff";
  GDALDataType type = gdal_type_of(format.channel_type);
  if (type == GDT_Unknown) fail_arg(std::string("unsupported channel type ") + channel_type_name(format.channel_type));
  bool const int8_as_byte = format.channel_type == VW_CHANNEL_INT8 && type == GDT_Byte;
  if (int8_as_byte && !gtiff) {
    m_format.channel_type = VW_CHANNEL_UINT8;
  } else if (!takes(type)) {
    if (type != GDT_Byte && takes(GDT_UInt16)) {
      type = GDT_UInt16;
      m_format.channel_type = VW_CHANNEL_UINT16;
    } else if (takes(GDT_Byte)) {
      type = GDT_Byte;
      m_format.channel_type = VW_CHANNEL_UINT8;
    } else {
      fail_arg("the driver writes none of the channel types FileIO has");
    }
  }
  m_impl->type = type;

  // Creation options.
  CPLStringList create_options;
  std::string const compression = upper(options.compression);
  if (gtiff) {
    create_options.SetNameValue("BIGTIFF", "IF_SAFER");
    if (options.tiled) {
      if (options.block_size.x() <= 0 || options.block_size.y() <= 0 || options.block_size.x() % 16 ||
          options.block_size.y() % 16)
        fail_arg("tile size " + std::to_string(options.block_size.x()) + "x" +
                 std::to_string(options.block_size.y()) + " is not a positive multiple of 16");
      create_options.SetNameValue("TILED", "YES");
      create_options.SetNameValue("BLOCKXSIZE", std::to_string(options.block_size.x()).c_str());
      create_options.SetNameValue("BLOCKYSIZE", std::to_string(options.block_size.y()).c_str());
    } else if (options.block_size.y() > 0) {
      create_options.SetNameValue("BLOCKYSIZE", std::to_string(options.block_size.y()).c_str());
    }
    if (compression == "" || compression == "NONE") {
    } else if (compression == "LZW" || compression == "DEFLATE" || compression == "PACKBITS") {
      create_options.SetNameValue("COMPRESS", compression.c_str());
    } else {
      fail_arg("unknown compression \"" + options.compression + "\"");
    }
    if (options.compression_level < -1 || options.compression_level > 9)
      fail_arg("compression level " + std::to_string(options.compression_level) + " is not in 0..9");
    if (compression == "DEFLATE" && options.compression_level >= 0)
      create_options.SetNameValue("ZLEVEL", std::to_string(options.compression_level).c_str());
    if (int8_as_byte) create_options.SetNameValue("PIXELTYPE", "SIGNEDBYTE");
    if (m_format.pixel_format == VW_PIXEL_RGB || m_format.pixel_format == VW_PIXEL_RGBA)
      create_options.SetNameValue("PHOTOMETRIC", "RGB");
    if (pixel_format_has_alpha(m_format.pixel_format)) create_options.SetNameValue("ALPHA", "YES");
  } else if (compression != "" && compression != "NONE") {
    fail_arg("compression \"" + options.compression + "\" is only offered for GTiff");
  }

  m_impl->out = std::make_unique<AtomicFileWriter>(filename, m_driver_name,  // GDAL writes by path
                                                   AtomicFileWriter::Temporary::by_name);
  ScopedConfigOption pam("GDAL_PAM_ENABLED", "NO");
  GdalErrorCapture capture;
  if (m_impl->via_copy) {
    m_impl->wds = GDALCreate(GDALGetDriverByName("MEM"), "", format.cols, format.rows,
                             m_impl->bands, type, nullptr);
  } else {
    m_impl->wds = GDALCreate(driver, m_impl->out->temporary_path().c_str(), format.cols,
                             format.rows, m_impl->bands, type, create_options.List());
  }
  if (!m_impl->wds) fail_arg("cannot create the file: " + capture.reason());
  if (pixel_format_has_alpha(m_format.pixel_format))
    GDALSetRasterColorInterpretation(GDALGetRasterBand(m_impl->wds, m_impl->bands), GCI_AlphaBand);
  int bx = 0, by = 0;
  GDALGetBlockSize(GDALGetRasterBand(m_impl->wds, 1), &bx, &by);
  m_impl->block = Vector2i(bx > 0 ? std::min(bx, format.cols) : format.cols,
                           by > 0 ? std::min(by, format.rows) : format.rows);
  if (m_impl->via_copy) m_impl->block = Vector2i(format.cols, format.rows);
  m_geo.nodata.resize(std::size_t(m_impl->bands));
}

DiskImageResourceGDAL::~DiskImageResourceGDAL() {
  if (m_impl && m_impl->out && !m_impl->committed) {
    std::error_code ec;
    std::filesystem::remove(m_impl->out->temporary_path() + ".aux.xml", ec);
  }
}

int DiskImageResourceGDAL::open_handles() const {
  std::lock_guard lock(m_impl->mutex);
  return m_impl->open_handles;
}

Vector2i DiskImageResourceGDAL::native_block_size() const { return m_impl->block; }

Vector2i DiskImageResourceGDAL::block_write_size() const {
  return m_impl->out ? m_impl->block : Vector2i(cols(), rows());
}

std::optional<double> DiskImageResourceGDAL::nodata(int band) const {
  if (band < 0 || std::size_t(band) >= m_geo.nodata.size())
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\" has no band " << band);
  return m_geo.nodata[std::size_t(band)];
}

void DiskImageResourceGDAL::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (m_impl->out)
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\" is open for writing");
  if (!check_bbox(bbox, cols(), rows()))
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  int const w = bbox.width(), h = bbox.height();
  if (dst.cols() != w || dst.rows() != h || dst.planes() != planes())
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": destination is " << dst.cols()
                           << "x" << dst.rows() << "x" << dst.planes() << ", region is " << w
                           << "x" << h << "x" << planes());
  if (w == 0 || h == 0) return;
  Lease lease(*m_impl);
  int const bands = m_impl->bands;
  std::size_t const size = std::size_t(GDALGetDataTypeSizeBytes(m_impl->type));
  bool const interleaved = m_format.pixel_format != VW_PIXEL_SCALAR;

  // The caller's buffer has the file's layout: GDAL fills it directly.
  if (!m_impl->palette && dst.format.pixel_format == pixel_format() &&
      dst.format.channel_type == channel_type() && dst.cstride > 0 && dst.rstride > 0 &&
      (interleaved || dst.pstride > 0)) {
    raster_io(lease.get(), GF_Read, m_filename, bbox.min()(0), bbox.min()(1), w, h, dst.data,
              m_impl->type, bands, dst.cstride, dst.rstride,
              interleaved ? GSpacing(size) : GSpacing(dst.pstride));
    return;
  }

  // Else strips of rows through a temporary of at most about 16 MB, converted into dst.
  std::size_t const row_bytes = std::size_t(w) * size * std::size_t(bands);
  int const strip = int(std::clamp<std::size_t>((std::size_t(16) << 20) / row_bytes, 1, std::size_t(h)));
  std::vector<unsigned char> buffer(row_bytes * std::size_t(strip));
  std::vector<unsigned char> expanded;
  for (int y0 = 0; y0 < h; y0 += strip) {
    int const n = std::min(strip, h - y0);
    GSpacing const pixel = interleaved ? GSpacing(size * bands) : GSpacing(size);
    GSpacing const line = pixel * w;
    GSpacing const band = interleaved ? GSpacing(size) : line * n;
    raster_io(lease.get(), GF_Read, m_filename, bbox.min()(0), bbox.min()(1) + y0, w, n,
              buffer.data(), m_impl->type, bands, pixel, line, band);
    ImageFormat f = m_format;
    f.cols = w;
    f.rows = n;
    ImageBuffer src = ImageBuffer::contiguous(buffer.data(), f);
    if (m_impl->palette) {
      int const ch = num_channels(pixel_format());
      expanded.resize(std::size_t(w) * std::size_t(n) * std::size_t(ch));
      auto const* index = reinterpret_cast<uint16 const*>(buffer.data());
      std::array<uint8, 4> const none{0, 0, 0, 0};
      for (std::size_t i = 0; i < std::size_t(w) * std::size_t(n); ++i) {
        auto const& e = index[i] < m_impl->table.size() ? m_impl->table[index[i]] : none;
        std::memcpy(&expanded[i * std::size_t(ch)], e.data(), std::size_t(ch));
      }
      src = ImageBuffer::contiguous(expanded.data(), f);
    }
    ImageBuffer part = dst;
    part.data = static_cast<unsigned char*>(dst.data) + std::ptrdiff_t(y0) * dst.rstride;
    part.format.rows = n;
    convert(part, src, read_conversion(dst));
  }
}

void DiskImageResourceGDAL::write(ImageBuffer const& src, BBox2i const& bbox) {
  Impl& im = *m_impl;
  if (!im.out || im.committed)
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\" is not open for writing");
  if (im.failed) vw_throw(IOErr() << "GDAL file \"" << m_filename << "\": an earlier write failed");
  if (!check_bbox(bbox, cols(), rows()) || src.cols() != bbox.width() || src.rows() != bbox.height())
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": write region outside the "
                           << cols() << "x" << rows() << " image or unlike the source");
  int const w = bbox.width(), h = bbox.height();
  if (w == 0 || h == 0) return;
  ImageFormat f = m_format;
  f.cols = w;
  f.rows = h;
  std::size_t const size = channel_size(f.channel_type);
  std::vector<unsigned char> buffer(std::size_t(w) * std::size_t(h) * size * std::size_t(im.bands));
  convert(ImageBuffer::contiguous(buffer.data(), f), src, write_conversion(src));
  bool const interleaved = f.pixel_format != VW_PIXEL_SCALAR;
  GSpacing const pixel = interleaved ? GSpacing(size * im.bands) : GSpacing(size);
  GSpacing const line = pixel * w;
  GSpacing const band = interleaved ? GSpacing(size) : line * h;
  {
    detail::ScopeFail mark([&] { im.failed = true; });
    ScopedConfigOption pam("GDAL_PAM_ENABLED", "NO");
    raster_io(im.wds, GF_Write, m_filename, bbox.min()(0), bbox.min()(1), w, h, buffer.data(),
              im.type, im.bands, pixel, line, band);
  }
  im.written += uint64(w) * uint64(h);
}

void DiskImageResourceGDAL::flush() {
  Impl& im = *m_impl;
  if (!im.out || im.committed || im.failed || im.written < uint64(cols()) * uint64(rows())) return;
  ScopedConfigOption pam("GDAL_PAM_ENABLED", "NO");
  GdalErrorCapture capture;
  if (im.via_copy) {
    GDALDatasetH copy = GDALCreateCopy(im.wdriver, im.out->temporary_path().c_str(), im.wds, FALSE,
                                       nullptr, nullptr, nullptr);
    if (copy) GDALClose(copy);
    if (!copy || capture.failed()) {
      im.failed = true;
      im.out->fail(capture.reason());
    }
    GDALClose(im.wds);
    im.wds = nullptr;
  } else {
    GDALFlushCache(im.wds);
    GDALClose(im.wds);
    im.wds = nullptr;
    if (capture.failed()) {
      im.failed = true;
      im.out->fail(capture.reason());
    }
  }
  im.out->commit();
  im.committed = true;
}

void DiskImageResourceGDAL::set_geo_info(GdalGeoInfo const& geo) {
  Impl& im = *m_impl;
  if (!im.wds)
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": georeferencing can only be set on a new file");
  if (!geo.nodata.empty() && geo.nodata.size() != std::size_t(im.bands))
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": " << geo.nodata.size()
                           << " nodata values for " << im.bands << " bands");
  GdalErrorCapture capture;
  if (geo.has_geotransform) {
    double gt[6];
    std::copy(geo.geotransform.begin(), geo.geotransform.end(), gt);
    GDALSetGeoTransform(im.wds, gt);
  }
  if (!geo.projection_wkt.empty()) GDALSetProjection(im.wds, geo.projection_wkt.c_str());
  for (std::size_t b = 0; b < geo.nodata.size(); ++b)
    if (geo.nodata[b]) GDALSetRasterNoDataValue(GDALGetRasterBand(im.wds, int(b) + 1), *geo.nodata[b]);
  if (!geo.nodata.empty() && geo.nodata[0]) m_nodata_write = geo.nodata[0];
  if (capture.failed())
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": cannot store the georeferencing: "
                           << capture.reason());
  m_geo = geo;
  m_geo.nodata.resize(std::size_t(im.bands));
}

void DiskImageResourceGDAL::set_nodata_write(double value) {
  Impl& im = *m_impl;
  if (!im.wds || im.written > 0)
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": nodata can only be set on a new file before writing");
  GdalErrorCapture capture;
  for (int b = 1; b <= im.bands; ++b) GDALSetRasterNoDataValue(GDALGetRasterBand(im.wds, b), value);
  if (capture.failed())
    vw_throw(ArgumentErr() << "GDAL file \"" << m_filename << "\": cannot store the nodata value: " << capture.reason());
  m_geo.nodata.assign(std::size_t(im.bands), value);
  DiskImageResource::set_nodata_write(value);
}

bool DiskImageResourceGDAL::supports(std::string const& filename) {
  gdal_init();
  GdalErrorCapture capture;
  return GDALIdentifyDriverEx(filename.c_str(), GDAL_OF_RASTER, nullptr, nullptr) != nullptr;
}

std::unique_ptr<DiskImageResource> DiskImageResourceGDAL::open_any(std::string const& filename) {
  std::string const ext = lower_extension(filename);
  if (!ext.empty() && DiskImageResource::has_file_type(ext)) return DiskImageResource::open(filename);
  return construct_open(filename);
}

std::vector<std::string> const& DiskImageResourceGDAL::extensions() {
  static std::vector<std::string> const present = [] {
    gdal_init();
    std::vector<std::string> out;
    for (auto const& e : extension_table())
      for (char const* name : e.drivers)
        if (GDALGetDriverByName(name)) {
          out.push_back(e.extension);
          break;
        }
    return out;
  }();
  return present;
}

std::unique_ptr<DiskImageResource> DiskImageResourceGDAL::construct_open(std::string const& filename) {
  return std::make_unique<DiskImageResourceGDAL>(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResourceGDAL::construct_create(std::string const& filename,
                                                                           ImageFormat const& format,
                                                                           ImageWriteOptions const& options) {
  return std::make_unique<DiskImageResourceGDAL>(filename, format, options);
}

} // namespace vw
