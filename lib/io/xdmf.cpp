#include "io/xdmf.hpp"

#include <sstream>

#include "config/schema.hpp"

namespace gouge {

std::string xdmf_path_for(const std::string& h5_path) {
  std::string stem = h5_path;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem + ".xdmf";
}

namespace {

// A dataset of the given shape ("N 3"), referenced by the file's name alone: the sidecar sits
// beside it, and ParaView resolves the name relative to the .xdmf.
std::string item(const std::string& file, const std::string& dataset, const std::string& dims, const char* type,
                 int precision) {
  std::ostringstream x;
  x << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"" << precision
    << "\" Format=\"HDF\">" << file << ":" << dataset << "</DataItem>";
  return x.str();
}

// The file's name as XML character data: a legal file name such as "a&b<c.h5" would
// otherwise break the sidecar for every reader.
std::string xml_text(const std::string& raw) {
  std::string out;
  for (const char c : raw) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base_name(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct GridWriter {
  std::ostringstream x;
  // The comment does not name the file: "--" is not allowed inside an XML comment, and a
  // file name may hold it (run--1.h5).
  GridWriter(const char* grid, double time) {
    x << "<?xml version=\"1.0\" ?>\n<!-- sidecar of the HDF5 file its DataItems name: open this file in ParaView -->\n"
      << "<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"" << grid << "\" GridType=\"Uniform\">\n"
      << "   <Time Value=\"" << format_double(time) << "\"/>\n";
  }
  void attribute(const char* name, const char* kind, const char* center, const std::string& data) {
    x << "   <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"" << center << "\">\n      "
      << data << "\n   </Attribute>\n";
  }
  std::string finish() {
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    return x.str();
  }
};

}  // namespace

std::string xdmf_sidecar_text(const std::string& h5_path, const State& state) {
  const std::size_t n = state.particles.size();
  const std::string file = xml_text(base_name(h5_path));
  // Time-dependent elements hold one frame (F = 1) in every file the tools write, so the whole
  // (1, N, 3) value is the frame. ParaView's Xdmf3 readers (its default for .xdmf) read no
  // points through a HyperSlab item, and make no cells of a Polyvertex without explicit
  // connectivity, hence the plain references and the inline 0..N-1 list.
  const std::string frame = "1 " + std::to_string(n) + " 3";
  GridWriter g("particles", state.time);
  g.x << "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
      << "      <DataItem Dimensions=\"" << n << "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
  for (std::size_t k = 0; k < n; ++k) g.x << (k % 20 ? " " : "\n        ") << k;
  g.x << "\n      </DataItem>\n   </Topology>\n"
      << "   <Geometry GeometryType=\"XYZ\">\n      " << item(file, "/particles/all/position/value", frame, "Float", 8)
      << "\n   </Geometry>\n";
  const std::string nn = std::to_string(n);
  g.attribute("radius", "Scalar", "Node", item(file, "/particles/all/radius", nn, "Float", 8));
  g.attribute("velocity", "Vector", "Node", item(file, "/particles/all/velocity/value", frame, "Float", 8));
  g.attribute("angular_velocity", "Vector", "Node",
              item(file, "/particles/all/angular_velocity/value", frame, "Float", 8));
  g.attribute("force", "Vector", "Node", item(file, "/particles/all/force/value", frame, "Float", 8));
  g.attribute("group", "Scalar", "Node", item(file, "/particles/all/group", nn, "Int", 4));
  g.attribute("id", "Scalar", "Node", item(file, "/particles/all/id", nn, "Int", 8));
  return g.finish();
}

std::string network_xdmf_text(const std::string& h5_path, std::size_t contacts, double time) {
  const std::string file = xml_text(base_name(h5_path));
  const std::string c = std::to_string(contacts);
  GridWriter g("contact_network", time);
  g.x << "   <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << c << "\" NodesPerElement=\"2\">\n      "
      << item(file, "/contact_network/segments", c + " 2", "Int", 8) << "\n   </Topology>\n"
      << "   <Geometry GeometryType=\"XYZ\">\n      "
      << item(file, "/contact_network/points", std::to_string(2 * contacts) + " 3", "Float", 8)
      << "\n   </Geometry>\n";
  g.attribute("fn", "Scalar", "Cell", item(file, "/contact_network/fn", c, "Float", 8));
  g.attribute("ft", "Scalar", "Cell", item(file, "/contact_network/ft", c, "Float", 8));
  g.attribute("strong", "Scalar", "Cell", item(file, "/contact_network/strong", c, "Char", 1));
  return g.finish();
}

}  // namespace gouge
