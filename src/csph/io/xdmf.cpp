#include "csph/io/xdmf.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "csph/core/require.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/io/snapshot.hpp"

namespace csph {

namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<Xdmf Version=\"3.0\">\n"
    "  <Domain>\n"
    "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
constexpr const char* kFooter =
    "    </Grid>\n"
    "  </Domain>\n"
    "</Xdmf>\n";
constexpr const char* kGridIndent = "      ";

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Shortest text that reads back as the same double.
std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

const char* attribute_type(FieldType t) {
  switch (t) {
    case FieldType::vec3:
      return "Vector";
    case FieldType::sym6:
      return "Tensor6";
    default:
      return "Scalar";
  }
}

std::string data_item(FieldType t, std::size_t n, const std::string& h5, std::string_view field) {
  const bool is_int = t == FieldType::i64 || t == FieldType::i32;
  const int precision = t == FieldType::i32 ? 4 : 8;
  std::string dims = std::to_string(n);
  if (components(t) > 1) dims.append(1, ' ').append(std::to_string(components(t)));
  return "<DataItem Format=\"HDF\" NumberType=\"" + std::string(is_int ? "Int" : "Float") +
         "\" Precision=\"" + std::to_string(precision) + "\" Dimensions=\"" + dims + "\">" +
         xml_escape(h5) + ":/particles/" + xml_escape(field) + "</DataItem>";
}

}  // namespace

XdmfSeries::XdmfSeries(std::string xdmf_path) : path_(std::move(xdmf_path)) {}

void XdmfSeries::add(const std::string& h5_relative_path, double time, std::size_t n,
                     const ParticleStore& ps) {
  const std::string in = "\n      ";  // child indentation relative to the grid's own
  const std::string name = fs::path(h5_relative_path).stem().string();
  std::string x = "<Grid Name=\"" + xml_escape(name) + "\" GridType=\"Uniform\">";
  x += in + "  <Time Value=\"" + format_double(time) + "\"/>";
  x += in + "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
       "\" NodesPerElement=\"1\"/>";
  x += in + "  <Geometry GeometryType=\"XYZ\">";
  x += in + "    " + data_item(FieldType::vec3, n, h5_relative_path, "position");
  x += in + "  </Geometry>";
  for (int k = 0; k < kFieldCount; ++k) {
    const FieldSpec& s = kFieldTable[k];
    if (!ps.enabled(k) || !io_detail::writes_field(k, io_detail::FileKind::snapshot)) continue;
    if (s.is_position()) continue;  // it is the geometry
    x += in + "  <Attribute Name=\"" + xml_escape(s.name) + "\" AttributeType=\"" +
         attribute_type(s.type) + "\" Center=\"Node\">";
    x += in + "    " + data_item(s.type, n, h5_relative_path, s.name);
    x += in + "  </Attribute>";
  }
  x += in + "</Grid>";
  entries_.push_back({time, std::move(x)});
}

void XdmfSeries::write() const {
  std::string text = kHeader;
  for (const auto& e : entries_) text += kGridIndent + e.xml + "\n";
  text += kFooter;

  std::error_code ec;
  const fs::path dir = fs::path(path_).parent_path();
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(path_ + ": cannot create directory (" + ec.message() + ")");
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      const int err = errno;  // the failed write's, as the stream does not keep it
      fs::remove(tmp, ec);
      throw RuntimeFailure(tmp + ": cannot write XDMF file (" + std::strerror(err) + ")");
    }
  }
  try {
    h5::replace_file(tmp, path_);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void XdmfSeries::load_existing(double up_to_time) {
  entries_.clear();
  std::error_code ec;
  if (!fs::exists(path_, ec)) return;
  std::ifstream in(path_, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw InputError(path_ + ": cannot read XDMF file");
  const std::string text = ss.str();
  if (text.find("CollectionType=\"Temporal\"") == std::string::npos)
    throw InputError(path_ + ": not an XDMF temporal collection");

  // Uniform grids do not nest, so each one runs from its opening tag to the next </Grid>.
  const std::string open = "<Grid ", close = "</Grid>", time_key = "<Time Value=\"";
  for (std::size_t pos = text.find(open); pos != std::string::npos; pos = text.find(open, pos)) {
    const std::size_t tag_end = text.find('>', pos);
    if (tag_end == std::string::npos) throw InputError(path_ + ": truncated XDMF file");
    if (text.substr(pos, tag_end - pos).find("GridType=\"Uniform\"") == std::string::npos) {
      pos = tag_end;
      continue;
    }
    const std::size_t end = text.find(close, tag_end);
    if (end == std::string::npos) throw InputError(path_ + ": truncated XDMF file");
    const std::string block = text.substr(pos, end + close.size() - pos);
    const std::size_t t0 = block.find(time_key);
    const std::size_t tv = t0 == std::string::npos ? t0 : t0 + time_key.size();
    const std::size_t t1 = tv == std::string::npos ? tv : block.find('"', tv);
    double t = 0;
    if (t1 == std::string::npos ||
        std::from_chars(block.data() + tv, block.data() + t1, t).ec != std::errc{})
      throw InputError(path_ + ": XDMF grid without a readable <Time Value=...>");
    if (t <= up_to_time) entries_.push_back({t, block});
    pos = end + close.size();
  }
}

}  // namespace csph
