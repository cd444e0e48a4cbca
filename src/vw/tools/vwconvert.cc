// vwconvert <source> <destination>: copies an image file into another file, converting its
// format by the destination's extension (as listing 1 of the user guide does), and
// optionally its channel type, JPEG quality, TIFF/EXR tiling and compression. The copy is
// streamed block by block, so it works on images larger than memory; a progress bar shows
// on large images unless --quiet.
#include "ToolCommon.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Progress.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/ReadWrite.h>

#include <algorithm>
#include <cctype>
#include <iostream>
#include <string>

namespace po = boost::program_options;
using namespace vw;

namespace {

ChannelTypeEnum parse_channel_type(std::string const& given) {
  std::string name = given;
  for (char& c : name) c = char(std::toupper(static_cast<unsigned char>(c)));
  for (ChannelTypeEnum t : {VW_CHANNEL_INT8, VW_CHANNEL_UINT8, VW_CHANNEL_INT16, VW_CHANNEL_UINT16,
                            VW_CHANNEL_INT32, VW_CHANNEL_UINT32, VW_CHANNEL_INT64, VW_CHANNEL_UINT64,
                            VW_CHANNEL_FLOAT32, VW_CHANNEL_FLOAT64})
    if (name == channel_type_name(t)) return t;
  vw_throw(ArgumentErr() << "unknown --channel-type \"" << given
                         << "\" (uint8, int8, uint16, int16, uint32, int32, uint64, int64, float32, float64)");
}

constexpr int64 progress_bar_pixels = 4096 * 4096;  // smaller images convert in a blink

int convert(int argc, char** argv) {
  tools::ToolOptions tool("vwconvert", "vwconvert [options] <source> <destination>",
                          "Copies an image file into another, converting its file format by the\n"
                          "destination's extension (.png .jpg .tif .exr .img and the formats GDAL reads).");
  std::string source, destination, channel_type, compression;
  int jpeg_quality = 95, compression_level = -1, block_size = 256, threads = 0;
  bool tiled = false;
  tool.options.add_options()
    ("channel-type", po::value(&channel_type), "Channel type of the output: uint8, int8, uint16, int16, uint32, int32, float32, float64 (default: the source's)")
    ("jpeg-quality", po::value(&jpeg_quality)->default_value(95), "JPEG quality, 1 (smallest) to 100 (best)")
    ("compression", po::value(&compression), "Compression: for TIFF none, lzw, deflate, packbits; for OpenEXR none, rle, zips, zip, piz")
    ("compression-level", po::value(&compression_level)->default_value(-1), "Deflate level for PNG and TIFF, 0 to 9 (-1: the format's default)")
    ("tiled", po::bool_switch(&tiled), "Write a tiled file (TIFF, OpenEXR)")
    ("block-size", po::value(&block_size)->default_value(256), "Tile size, or rows per strip, of the output")
    ("threads", po::value(&threads)->default_value(0), "Threads to use (0: one per core)");
  tool.hidden.add_options()
    ("source", po::value(&source), "source file")
    ("destination", po::value(&destination), "destination file");
  tool.positional.add("source", 1).add("destination", 1);
  po::variables_map vm;
  if (!tools::parse_options(tool, argc, argv, vm)) return 0;
  if (source.empty() || destination.empty())
    vw_throw(ArgumentErr() << "need a source and a destination file (see vwconvert --help)");
  if (block_size <= 0) vw_throw(ArgumentErr() << "--block-size must be positive, not " << block_size);

  auto src = DiskImageResource::open(source);
  ImageFormat format = src->format();
  if (!channel_type.empty()) format.channel_type = parse_channel_type(channel_type);
  ImageWriteOptions options;
  options.jpeg_quality = jpeg_quality;
  options.compression = compression;
  options.compression_level = compression_level;
  options.tiled = tiled;
  options.block_size = Vector2i(block_size, block_size);
  auto dst = DiskImageResource::create(destination, format, options);
  vw_out(DebugMessage, "console") << source << ": " << src->cols() << "x" << src->rows() << "x"
                                  << src->planes() << " " << pixel_format_name(src->pixel_format()) << " "
                                  << channel_type_name(src->channel_type()) << " -> " << destination << ": "
                                  << pixel_format_name(dst->pixel_format()) << " "
                                  << channel_type_name(dst->channel_type()) << "\n";

  TerminalProgressCallback bar("console", "Converting: ");
  RasterizeOptions run;
  run.num_threads = threads;
  if (int64(src->cols()) * src->rows() >= progress_bar_pixels) run.progress = &bar;
  copy_resource(*dst, *src, run);
  dst.reset();  // closes the file
  vw_out(DebugMessage, "console") << "wrote " << destination << "\n";
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return tools::run_tool("vwconvert", [&] { return convert(argc, argv); });
}
