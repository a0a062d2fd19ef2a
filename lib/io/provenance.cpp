#include "io/provenance.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"

#ifndef GOUGE_VERSION
#define GOUGE_VERSION "unknown"
#endif

namespace gouge {

std::string version_string() { return GOUGE_VERSION; }

namespace {

// SHA-256 as specified in FIPS 180-4, section 6.2.
class Sha256 {
 public:
  void update(const unsigned char* data, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      block_[fill_++] = data[k];
      if (fill_ == 64) {
        compress();
        fill_ = 0;
      }
    }
    bits_ += 8ull * n;
  }
  std::string hex() {
    const std::uint64_t total = bits_;
    const unsigned char one = 0x80, zero = 0;
    update(&one, 1);
    while (fill_ != 56) update(&zero, 1);
    unsigned char len[8];
    for (int k = 0; k < 8; ++k) len[k] = static_cast<unsigned char>(total >> (56 - 8 * k));
    update(len, 8);
    std::string out;
    char buf[9];
    for (auto v : h_) {
      std::snprintf(buf, sizeof buf, "%08x", v);
      out += buf;
    }
    return out;
  }

 private:
  static std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }
  void compress() {
    static const std::uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
        0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
        0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
        0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
        0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
        0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
        0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
    std::uint32_t w[64];
    for (int t = 0; t < 16; ++t)
      w[t] = (std::uint32_t(block_[4 * t]) << 24) | (std::uint32_t(block_[4 * t + 1]) << 16) |
             (std::uint32_t(block_[4 * t + 2]) << 8) | std::uint32_t(block_[4 * t + 3]);
    for (int t = 16; t < 64; ++t) {
      const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
      const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
      w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], h = h_[7];
    for (int t = 0; t < 64; ++t) {
      const std::uint32_t t1 = h + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[t] + w[t];
      const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
      h = g; g = f; f = e; e = d + t1; d = c; c = b; b = a; a = t1 + t2;
    }
    h_[0] += a; h_[1] += b; h_[2] += c; h_[3] += d; h_[4] += e; h_[5] += f; h_[6] += g; h_[7] += h;
  }
  std::array<std::uint32_t, 8> h_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                  0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  unsigned char block_[64] = {};
  std::size_t fill_ = 0;
  std::uint64_t bits_ = 0;
};

}  // namespace

std::string sha256_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path + ": cannot open file to hash it");
  Sha256 sha;
  unsigned char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) sha.update(buf, n);
  std::fclose(f);
  return sha.hex();
}

void Provenance::add_parent(const std::string& path) {
  ParentFile p;
  p.path = path;
  p.sha256 = sha256_file(path);
  h5::File f = h5::File::open_read(path);
  if (h5::exists(f, "/gouge/provenance")) p.provenance_text = Provenance::read(f).text();
  parents.push_back(p);
}

std::string Provenance::text() const {
  std::ostringstream out;
  out << "tool: " << tool << "\nversion: " << version << "\ncommand: " << command_line << "\nseed: " << seed
      << "\n";
  for (const auto& p : parents) {
    out << "parent: " << p.path << " sha256 " << p.sha256 << "\n";
    std::istringstream nested(p.provenance_text);
    for (std::string line; std::getline(nested, line);) out << "  " << line << "\n";
  }
  return out.str();
}

void Provenance::write(const h5::File& f, const std::string& group) const {
  h5::create_group(f, group);
  h5::set_attr(f, group, "tool", tool);
  h5::set_attr(f, group, "version", version);
  h5::set_attr(f, group, "command_line", command_line);
  h5::set_attr(f, group, "seed", seed);
  h5::write_string(f, group + "/config", config_ini);
  for (std::size_t k = 0; k < parents.size(); ++k) {
    const std::string g = group + "/parents/" + std::to_string(k);
    h5::create_group(f, g);
    h5::set_attr(f, g, "path", parents[k].path);
    h5::set_attr(f, g, "sha256", parents[k].sha256);
    h5::write_string(f, g + "/provenance", parents[k].provenance_text);
  }
}

Provenance Provenance::read(const h5::File& f, const std::string& group) {
  Provenance p;
  auto attr = [&](const char* name) { return h5::has_attr(f, group, name) ? h5::attr_text(f, group, name) : ""; };
  p.tool = attr("tool");
  p.version = attr("version");
  p.command_line = attr("command_line");
  p.seed = attr("seed");
  if (h5::exists(f, group + "/config")) p.config_ini = h5::read_string(f, group + "/config");
  if (h5::exists(f, group + "/parents")) {
    for (const auto& name : h5::member_names(f, group + "/parents")) {
      const std::string g = group + "/parents/" + name;
      ParentFile parent;
      parent.path = h5::attr_text(f, g, "path");
      parent.sha256 = h5::attr_text(f, g, "sha256");
      if (h5::exists(f, g + "/provenance")) parent.provenance_text = h5::read_string(f, g + "/provenance");
      p.parents.push_back(parent);
    }
  }
  return p;
}

}  // namespace gouge
