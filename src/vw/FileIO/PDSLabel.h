// PDSLabel: a reader of PDS3 labels (the ODL "KEYWORD = value" text at the start of a PDS
// .img file or in a detached .lbl file). It knows OBJECT/END_OBJECT and GROUP/END_GROUP
// nesting, quoted strings spanning lines, 'symbols', units <...>, sequences (a, b) and sets
// {a, b} (nested), /* comments */, a bare word ending in '-' continued on the next line, and
// stops at the END statement. Labels are outside input: the parser reads at most
// max_label_bytes, nests at most max_depth deep, and reports anything else as IOErr naming
// the source and the line.
#ifndef VW_FILEIO_PDSLABEL_H
#define VW_FILEIO_PDSLABEL_H

#include <vw/FundamentalTypes.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vw {

/// One value of a label: a scalar (bare word, "string" or 'symbol', with an optional unit)
/// or a sequence / set of values.
struct PDSValue {
  enum class Kind { Word, String, Symbol, Sequence, Set };
  Kind kind = Kind::Word;
  /// The scalar's text: a bare word as written, a string without its quotes (each line
  /// break and the blanks around it become one space).
  std::string text;
  /// The unit without its brackets ("BYTES" for 600 <BYTES>), or "".
  std::string unit;
  /// The items of a sequence or set.
  std::vector<PDSValue> items;

  bool is_list() const { return kind == Kind::Sequence || kind == Kind::Set; }
};

/// The root of a label, or one OBJECT or GROUP in it.
struct PDSObject {
  std::string kind; ///< "OBJECT", "GROUP", or "" for the root
  std::string name; ///< the value of OBJECT = name
  std::vector<std::pair<std::string, PDSValue>> keywords; ///< in label order
  std::vector<PDSObject> children;

  /// The first keyword / child object of that name (case-insensitive), or nullptr.
  PDSValue const* keyword(std::string_view name) const;
  PDSObject const* child(std::string_view name) const;
};

class PDSLabel {
public:
  static constexpr std::size_t max_label_bytes = std::size_t(1) << 20;
  /// The deepest OBJECT/GROUP nesting, and separately the deepest nesting of lists.
  static constexpr int max_depth = 32;

  PDSLabel() = default;
  /// Parses text up to its END statement (looking at no more than max_label_bytes). `source`
  /// names the label in messages. IOErr for anything that is not a well-formed label.
  PDSLabel(std::string_view text, std::string source);

  /// Bytes of text up to END and the blanks and line break right after it.
  std::size_t end_offset() const { return m_end_offset; }
  PDSObject const& root() const { return m_root; }
  std::string const& source() const { return m_source; }

  /// A keyword by dotted path: "RECORD_BYTES", "^IMAGE", "IMAGE.LINES" (objects and groups by
  /// name, then the keyword; case-insensitive; the first match). nullptr when absent.
  PDSValue const* find(std::string_view path) const;
  /// An object or group by dotted path ("IMAGE", "FILE.IMAGE"); nullptr when absent.
  PDSObject const* find_object(std::string_view path) const;
  bool has(std::string_view path) const { return find(path) != nullptr; }

  /// The keyword at path as std::string (a scalar's text), int64 (decimal or radix
  /// "16#FF#") or double. IOErr naming the source and the key when it is absent or does not
  /// convert.
  template <class T> T get(std::string_view path) const;
  /// Like get, but std::nullopt when the keyword is absent.
  template <class T> std::optional<T> get_optional(std::string_view path) const {
    if (!has(path)) return std::nullopt;
    return get<T>(path);
  }

private:
  PDSObject m_root;
  std::string m_source;
  std::size_t m_end_offset = 0;
};

template <> std::string PDSLabel::get<std::string>(std::string_view path) const;
template <> int64 PDSLabel::get<int64>(std::string_view path) const;
template <> double PDSLabel::get<double>(std::string_view path) const;

/// A PDS integer: [+-]digits or [+-]radix#digits# (radix 2..16). nullopt if it is not one or
/// does not fit.
std::optional<int64> parse_pds_integer(std::string_view text);
/// A PDS real (or integer) as double; nullopt if it is not one.
std::optional<double> parse_pds_real(std::string_view text);

} // namespace vw

#endif // VW_FILEIO_PDSLABEL_H
