// Fuzz target of the PDS3 label parser (src/vw/FileIO/PDSLabel.h): any bytes either parse
// into a label within the documented limits or give vw::IOErr; every typed lookup of every
// keyword either converts or gives vw::IOErr. Anything else (a crash, another exception, a
// sanitizer report, a hang) is a finding.
#include <vw/FileIO/PDSLabel.h>
#include <vw/Core/Exception.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

void check(bool condition) {
  if (!condition) std::abort();
}

void check_value(vw::PDSValue const& v, int depth) {
  check(depth <= vw::PDSLabel::max_depth + 1);
  check(v.is_list() || v.items.empty());
  for (auto const& item : v.items) check_value(item, depth + 1);
}

// Walks the tree, looking every keyword up by its dotted path and converting it.
void walk(vw::PDSLabel const& label, vw::PDSObject const& node, std::string const& prefix, int depth) {
  check(depth <= vw::PDSLabel::max_depth);
  for (auto const& [key, value] : node.keywords) {
    check(!key.empty());
    check_value(value, 0);
    std::string const path = prefix + key;
    // Names with dots make paths ambiguous, so the lookup may find another keyword or none.
    (void)label.find(path);
    try { (void)label.get<vw::int64>(path); } catch (vw::IOErr const&) {}
    try { (void)label.get<double>(path); } catch (vw::IOErr const&) {}
    try { (void)label.get<std::string>(path); } catch (vw::IOErr const&) {}
  }
  for (auto const& child : node.children) {
    check(child.kind == "OBJECT" || child.kind == "GROUP");
    walk(label, child, prefix + child.name + ".", depth + 1);
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<char const*>(data), size);
  try {
    vw::PDSLabel label(text, "fuzz.lbl");
    check(label.end_offset() <= size && label.end_offset() <= vw::PDSLabel::max_label_bytes);
    walk(label, label.root(), "", 0);
    (void)label.find_object("IMAGE");
    (void)label.find("IMAGE.LINES");
  } catch (vw::IOErr const&) {
  }
  (void)vw::parse_pds_integer(text.substr(0, 64));
  (void)vw::parse_pds_real(text.substr(0, 64));
  return 0;
}
