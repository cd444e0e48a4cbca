// The driver registry behind DiskImageResource::open and ::create.
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageResourceGDAL.h>
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/DiskImageResourceOpenEXR.h>
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/DiskImageResourcePDS.h>
#include <vw/Core/Exception.h>

#include <cctype>
#include <filesystem>
#include <map>
#include <mutex>

namespace vw {
namespace {

struct Driver {
  DiskImageResource::OpenFn open_fn;
  DiskImageResource::CreateFn create_fn;
};

std::string normalize_extension(std::string ext) {
  if (!ext.empty() && ext[0] != '.') ext.insert(ext.begin(), '.');
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, Driver> drivers;
};

// ".img" is PDS's extension and also ERDAS Imagine's and others' that GDAL reads: a file
// with no PDS label goes to GDAL when GDAL recognizes it, else to PDS (whose error says
// that the label is missing).
std::unique_ptr<DiskImageResource> open_img(std::string const& filename) {
  if (!DiskImageResourcePDS::has_label(filename) && DiskImageResourceGDAL::supports(filename)) {
    try {
      return DiskImageResourceGDAL::construct_open(filename);
    } catch (IOErr const& e) {
      vw_throw(IOErr() << "\"" << filename << "\": no PDS label, and GDAL cannot read it either: " << e.what());
    }
  }
  return DiskImageResourcePDS::construct_open(filename);
}

void register_builtin(Registry& r) {
  // GDAL first: it never lists a native driver's extension, and a native line below wins anyway.
  for (std::string const& ext : DiskImageResourceGDAL::extensions())
    r.drivers["." + ext] = Driver{&DiskImageResourceGDAL::construct_open, &DiskImageResourceGDAL::construct_create};
  r.drivers[".png"] = Driver{&DiskImageResourcePNG::construct_open, &DiskImageResourcePNG::construct_create};
  r.drivers[".jpg"] = r.drivers[".jpeg"] = Driver{&DiskImageResourceJPEG::construct_open, &DiskImageResourceJPEG::construct_create};
  r.drivers[".exr"] = Driver{&DiskImageResourceOpenEXR::construct_open, &DiskImageResourceOpenEXR::construct_create};
  r.drivers[".tif"] = r.drivers[".tiff"] = Driver{&DiskImageResourceTIFF::construct_open, &DiskImageResourceTIFF::construct_create};
  r.drivers[".img"] = Driver{&open_img, &DiskImageResourcePDS::construct_create};
  r.drivers[".lbl"] = Driver{&DiskImageResourcePDS::construct_open, &DiskImageResourcePDS::construct_create};
}

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    register_builtin(*reg);
    return reg;
  }();
  return *r;
}

Driver find_driver(std::string const& filename) {
  std::string const ext = normalize_extension(std::filesystem::path(filename).extension().string());
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = ext.size() > 1 ? r.drivers.find(ext) : r.drivers.end();
  if (it == r.drivers.end())
    vw_throw(IOErr() << "\"" << filename << "\": unsupported file type \""
                     << (ext.size() > 1 ? ext : std::string("(no extension)")) << "\"");
  return it->second;
}

} // namespace

DiskImageResource::~DiskImageResource() = default;

std::unique_ptr<DiskImageResource> DiskImageResource::open(std::string const& filename) {
  return find_driver(filename).open_fn(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResource::create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options) {
  return find_driver(filename).create_fn(filename, format, options);
}

void DiskImageResource::register_file_type(std::string const& extension, OpenFn open_fn,
                                           CreateFn create_fn) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  r.drivers[normalize_extension(extension)] = Driver{open_fn, create_fn};
}

bool DiskImageResource::has_file_type(std::string const& extension) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return r.drivers.count(normalize_extension(extension)) != 0;
}

} // namespace vw
