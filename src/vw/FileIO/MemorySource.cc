// MemorySource and InputSource.
#include <vw/FileIO/MemorySource.h>

#include <vw/Core/Exception.h>

#include <cerrno>
#include <cstring>

namespace vw {

MemorySource::MemorySource(std::vector<unsigned char> bytes, std::string name)
    : m_owned(std::make_shared<std::vector<unsigned char> const>(std::move(bytes))),
      m_data(m_owned->data()), m_size(m_owned->size()), m_name(std::move(name)) {}

MemorySource::MemorySource(void const* data, std::size_t size, std::string name)
    : m_data(static_cast<unsigned char const*>(data)), m_size(size), m_name(std::move(name)) {}

FilePtr MemorySource::open_stream(char const* kind) const {
  // An empty buffer gives a stream at its end (glibc 2.22 on); fmemopen never writes in "rb".
  static unsigned char none = 0;
  FilePtr fp(::fmemopen(m_size ? const_cast<unsigned char*>(m_data) : &none, m_size, "rb"));
  if (!fp)
    vw_throw(IOErr() << "Unable to open " << kind << " file \"" << m_name << "\" in memory: " << std::strerror(errno));
  return fp;
}

FilePtr InputSource::open(char const* kind) const {
  if (memory) return memory->open_stream(kind);
  FilePtr fp(std::fopen(name.c_str(), "rb"));
  if (!fp) vw_throw(IOErr() << "Unable to open " << kind << " file \"" << name << "\": " << std::strerror(errno));
  return fp;
}

} // namespace vw
