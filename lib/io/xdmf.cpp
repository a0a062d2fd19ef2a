#include "io/xdmf.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "config/schema.hpp"
#include "core/error.hpp"

namespace gouge {

std::string xdmf_path_for(const std::string& h5_path) {
  std::string stem = h5_path;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem + ".xdmf";
}

namespace {

std::string frame_slab(const std::string& file, const std::string& dataset, std::size_t n, int width) {
  std::ostringstream x;
  x << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " " << width << "\">\n"
    << "        <DataItem Dimensions=\"3 3\" Format=\"XML\">0 0 0 1 1 1 1 " << n << " " << width << "</DataItem>\n"
    << "        <DataItem Dimensions=\"1 " << n << " " << width << "\" NumberType=\"Float\" Precision=\"8\" "
    << "Format=\"HDF\">" << file << ":" << dataset << "</DataItem>\n"
    << "      </DataItem>";
  return x.str();
}

std::string plain(const std::string& file, const std::string& dataset, std::size_t n, const char* type,
                  int precision) {
  std::ostringstream x;
  x << "<DataItem Dimensions=\"" << n << "\" NumberType=\"" << type << "\" Precision=\"" << precision
    << "\" Format=\"HDF\">" << file << ":" << dataset << "</DataItem>";
  return x.str();
}

}  // namespace

void write_xdmf_sidecar(const std::string& h5_path, const State& state) {
  const std::size_t n = state.particles.size();
  const auto slash = h5_path.rfind('/');
  const std::string file = slash == std::string::npos ? h5_path : h5_path.substr(slash + 1);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!-- sidecar of " << file << ": open this file in ParaView -->\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Uniform\">\n"
    << "   <Time Value=\"" << format_double(state.time) << "\"/>\n"
    << "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
    << "   <Geometry GeometryType=\"XYZ\">\n      " << frame_slab(file, "/particles/all/position/value", n, 3)
    << "\n   </Geometry>\n";
  auto attribute = [&](const char* name, const char* kind, const std::string& item) {
    x << "   <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"Node\">\n      " << item
      << "\n   </Attribute>\n";
  };
  attribute("radius", "Scalar", plain(file, "/particles/all/radius", n, "Float", 8));
  attribute("velocity", "Vector", frame_slab(file, "/particles/all/velocity/value", n, 3));
  attribute("angular_velocity", "Vector", frame_slab(file, "/particles/all/angular_velocity/value", n, 3));
  attribute("force", "Vector", frame_slab(file, "/particles/all/force/value", n, 3));
  attribute("group", "Scalar", plain(file, "/particles/all/group", n, "Int", 4));
  attribute("id", "Scalar", plain(file, "/particles/all/id", n, "Int", 8));
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";

  const std::string path = xdmf_path_for(h5_path);
  const std::string tmp = path + ".part-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << x.str();
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw Error(path + ": cannot write the XDMF sidecar");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot move the XDMF sidecar into place");
  }
}

}  // namespace gouge
