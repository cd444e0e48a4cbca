// The FileIO module in one include: pixel format descriptions, ImageBuffer conversion,
// DiskImageResource and its drivers, read_image and write_image, DiskImageView.
#ifndef VW_FILEIO_H
#define VW_FILEIO_H

#include <vw/FileIO/PixelFormat.h>
#include <vw/FileIO/ImageBuffer.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/DiskImageResourceOpenEXR.h>
#include <vw/FileIO/PDSLabel.h>
#include <vw/FileIO/DiskImageResourcePDS.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/WriteOptions.h>
#include <vw/FileIO/DiskImageResourceGDAL.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/FileIO/DiskImageView.h>

#endif // VW_FILEIO_H
