// Reading back what report.html holds: its embedded data, its self-test in headless Chromium,
// and the pixels of a PNG figure.
#pragma once
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace rvmedial::testing {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The JSON between <script type="application/json" id="rvmedial-data"> and </script>.
inline nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"rvmedial-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return {};
  const std::size_t from = a + open.size(), to = html.find("</script>", from);
  std::string text = html.substr(from, to - from);
  for (std::size_t at = text.find("<\\/"); at != std::string::npos; at = text.find("<\\/", at))
    text.replace(at, 3, "</");
  return nlohmann::json::parse(text);
}

inline std::vector<std::uint8_t> base64_bytes(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> out;
  int bits = 0;
  std::uint32_t buffer = 0;  // only its low `bits` (< 14) matter: unsigned, masked, no overflow
  for (char c : s) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding
    buffer = ((buffer << 6) | static_cast<std::uint32_t>(v)) & 0xffffu;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

template <class T>
std::vector<T> base64_array(const std::string& s) {
  const std::vector<std::uint8_t> b = base64_bytes(s);
  std::vector<T> out(b.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), b.data(), out.size() * sizeof(T));
  return out;
}

// Headless Chromium's flags on these machines (no network, no GPU, root).
inline std::string chromium_command(const std::filesystem::path& profile) {
  return "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--hide-scrollbars --window-size=1400,1000 --user-data-dir=" +
         profile.string();
}

// The page's #selftest result (see web/src/report.js), read from the DOM Chromium dumps.
inline nlohmann::json page_selftest(const std::filesystem::path& html,
                                    const std::filesystem::path& profile) {
  const std::string cmd = "timeout 180 " + chromium_command(profile) + " --dump-dom 'file://" +
                          std::filesystem::absolute(html).string() + "#selftest' 2>/dev/null";
  std::string dom;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {};
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) dom.append(buf, n);
  ::pclose(pipe);
  const std::string open = "<pre id=\"selftest\" hidden=\"\">";
  const std::size_t a = dom.find(open);
  if (a == std::string::npos) {
    ADD_FAILURE() << "no self-test result in the page's DOM: " << dom.substr(0, 2000);
    return {};
  }
  const std::size_t from = a + open.size();
  std::string text = dom.substr(from, dom.find("</pre>", from) - from);
  for (const auto& [entity, c] : {std::pair{"&quot;", "\""}, std::pair{"&lt;", "<"},
                                  std::pair{"&gt;", ">"}, std::pair{"&amp;", "&"}})
    for (std::size_t at = text.find(entity); at != std::string::npos; at = text.find(entity, at))
      text.replace(at, std::string(entity).size(), c);
  return nlohmann::json::parse(text, nullptr, false);
}

// An 8-bit RGB or RGBA PNG, unfiltered: width, height and the luminance variance of its
// pixels (0 for a blank image). Returns width -1 when the file is not such a PNG.
struct PngStats {
  int width = -1, height = -1;
  double variance = 0;
};
inline PngStats png_stats(const std::filesystem::path& file) {
  const std::string s = read_text(file);
  PngStats out;
  if (s.size() < 33 || s.compare(1, 3, "PNG") != 0) return out;
  auto be = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
  };
  const int w = static_cast<int>(be(16)), h = static_cast<int>(be(20));
  const int depth = static_cast<unsigned char>(s[24]), type = static_cast<unsigned char>(s[25]);
  if (depth != 8 || (type != 2 && type != 6) || s[28] != 0) return out;  // not interlaced
  const int channels = type == 6 ? 4 : 3;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= s.size();) {
    const std::uint32_t len = be(at);
    const std::string kind = s.substr(at + 4, 4);
    if (kind == "IDAT") idat += s.substr(at + 8, len);
    at += 12 + len;
  }
  const std::size_t stride = static_cast<std::size_t>(w) * channels;
  std::vector<unsigned char> raw((stride + 1) * static_cast<std::size_t>(h));
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      size != raw.size())
    return out;
  std::vector<unsigned char> img(stride * static_cast<std::size_t>(h)), prev(stride, 0);
  for (int y = 0; y < h; ++y) {
    const unsigned char filter = raw[static_cast<std::size_t>(y) * (stride + 1)];
    const unsigned char* in = raw.data() + static_cast<std::size_t>(y) * (stride + 1) + 1;
    unsigned char* row = img.data() + static_cast<std::size_t>(y) * stride;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<std::size_t>(channels) ? row[x - channels] : 0;
      const int b = prev[x];
      const int c = x >= static_cast<std::size_t>(channels) ? prev[x - channels] : 0;
      int p = 0;
      if (filter == 1) p = a;
      if (filter == 2) p = b;
      if (filter == 3) p = (a + b) / 2;
      if (filter == 4) {
        const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
        p = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
      }
      row[x] = static_cast<unsigned char>(in[x] + p);
    }
    std::copy(row, row + stride, prev.begin());
  }
  double sum = 0, sum2 = 0;
  const double n = static_cast<double>(w) * h;
  for (std::size_t i = 0; i + 2 < img.size(); i += static_cast<std::size_t>(channels)) {
    const double l = 0.299 * img[i] + 0.587 * img[i + 1] + 0.114 * img[i + 2];
    sum += l;
    sum2 += l * l;
  }
  out.width = w;
  out.height = h;
  out.variance = sum2 / n - (sum / n) * (sum / n);
  return out;
}

}  // namespace rvmedial::testing
