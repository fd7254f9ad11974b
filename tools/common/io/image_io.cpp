// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/image_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/detector.hpp"
#include "platform/files/regular_file.hpp"
#include "tools/common/cli/quiet_stderr.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"

namespace fidpose::tools {

namespace {

constexpr std::array<std::string_view, 14> kImageExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                               ".tiff", ".pgm", ".ppm",  ".pbm", ".pnm",
                                                               ".webp", ".jp2", ".sr",   ".ras"};
constexpr std::array<std::string_view, 10> kVideoExtensions = {".mp4", ".avi",  ".mkv", ".mov", ".webm",
                                                               ".mpg", ".mpeg", ".m4v", ".wmv", ".ogv"};

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, const std::string& ext) {
  return std::find(list.begin(), list.end(), ext) != list.end();
}

}  // namespace

bool hasImageExtension(const std::filesystem::path& path) {
  return contains(kImageExtensions, lowerExtension(path));
}

bool hasVideoExtension(const std::filesystem::path& path) {
  return contains(kVideoExtensions, lowerExtension(path));
}

std::vector<std::filesystem::path> listImages(const std::filesystem::path& folder) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (hasImageExtension(it->path())) files.push_back(it->path());
  }
  if (ec) throw ToolError(folder.string() + ": cannot list folder (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

std::uint32_t be32(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
}
std::uint32_t be16(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1]));
}
std::uint32_t le32(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}
std::uint32_t le16(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8;
}
unsigned byteAt(std::string_view b, std::size_t at) { return static_cast<unsigned char>(b[at]); }

/// PNG's CRC-32 (ISO 3309, the reflected polynomial 0xEDB88320) of `bytes`.
std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) c = table[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

int clampSide(std::uint32_t v) { return v > 0x7FFFFFFFu ? 0x7FFFFFFF : static_cast<int>(v); }

void parsePng(std::string_view b, ImageHeader* h) {
  h->format = "PNG";
  std::size_t pos = 8;
  bool seen_end = false;
  while (pos + 8 <= b.size()) {
    const std::uint32_t length = be32(b, pos);
    const std::string_view type = b.substr(pos + 4, 4);
    if (length > 0x7FFFFFFFu || b.size() - pos - 8 < std::size_t{length} + 4) {
      h->damage = "truncated: the data ends inside chunk " + std::string(type) + ", before the IEND chunk";
      return;
    }
    const std::string_view data = b.substr(pos + 8, length);
    if (crc32(b.substr(pos + 4, std::size_t{length} + 4)) != be32(b, pos + 8 + length) && h->damage.empty()) {
      h->damage = "damaged: CRC mismatch in chunk " + std::string(type);
    }
    if (type == "IHDR" && length >= 8) {
      h->width = clampSide(be32(data, 0));
      h->height = clampSide(be32(data, 4));
    } else if (type == "sBIT") {
      for (const char c : data)
        h->significant_bits = std::max(h->significant_bits, int{static_cast<unsigned char>(c)});
    } else if (type == "IEND") {
      seen_end = true;
      break;
    }
    pos += 12 + std::size_t{length};
  }
  if (!seen_end && h->damage.empty()) h->damage = "truncated: no IEND chunk";
}

/// A truncated PNG's whole chunks, then an IEND chunk: what libpng decodes when only the end is missing
/// (it refuses a file without IEND even when every pixel is there).
std::string pngWithEnd(std::string_view b) {
  std::size_t pos = 8;
  while (pos + 12 <= b.size()) {
    const std::uint32_t length = be32(b, pos);
    if (length > 0x7FFFFFFFu || b.size() - pos - 12 < std::size_t{length}) break;
    if (b.substr(pos + 4, 4) == "IEND") break;
    pos += 12 + std::size_t{length};
  }
  std::string out(b.substr(0, pos));
  out.append("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  return out;
}

bool isSof(unsigned m) { return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC; }

void parseJpeg(std::string_view b, ImageHeader* h) {
  h->format = "JPEG";
  constexpr const char* kTruncated = "truncated: no end-of-image marker (FFD9)";
  std::size_t pos = 2;
  while (true) {
    // A marker: 0xFF (fill bytes allowed) then its code.
    while (pos < b.size() && byteAt(b, pos) == 0xFF) ++pos;
    if (pos >= b.size()) break;
    if (pos == 0 || byteAt(b, pos - 1) != 0xFF) {
      h->damage = "damaged: bytes between JPEG segments";
      return;
    }
    const unsigned m = byteAt(b, pos++);
    if (m == 0xD9) return;                                // EOI: whole
    if ((m >= 0xD0 && m <= 0xD7) || m == 0x01) continue;  // no length
    if (pos + 2 > b.size()) break;
    const std::size_t length = be16(b, pos);
    if (length < 2 || pos + length > b.size()) break;
    if (isSof(m) && length >= 7 && h->width == 0) {
      h->height = static_cast<int>(be16(b, pos + 3));
      h->width = static_cast<int>(be16(b, pos + 5));
    }
    pos += length;
    if (m == 0xDA) {
      // Entropy-coded data up to the next marker (0xFF00 is a stuffed 0xFF, 0xFFD0..D7 restarts).
      while (pos + 1 < b.size()) {
        if (byteAt(b, pos) == 0xFF) {
          const unsigned next = byteAt(b, pos + 1);
          if (next == 0x00 || (next >= 0xD0 && next <= 0xD7)) {
            pos += 2;
            continue;
          }
          if (next != 0xFF) break;
        }
        ++pos;
      }
      if (pos + 1 >= b.size()) break;
    }
  }
  h->damage = kTruncated;
}

void parseBmp(std::string_view b, ImageHeader* h) {
  h->format = "BMP";
  if (b.size() < 26) {
    h->damage = "truncated: the BMP header is incomplete";
    return;
  }
  const std::uint32_t header_size = le32(b, 14);
  if (header_size == 12) {
    h->width = static_cast<int>(le16(b, 18));
    h->height = static_cast<int>(le16(b, 20));
  } else {
    const auto w = static_cast<std::int32_t>(le32(b, 18));
    const auto hh = static_cast<std::int32_t>(le32(b, 22));
    h->width = w < 0 ? 0 : w;
    h->height = hh == INT32_MIN ? 0x7FFFFFFF : std::abs(hh);
  }
  const std::uint32_t declared = le32(b, 2);
  if (declared != 0 && declared > b.size()) {
    h->damage = "truncated: " + std::to_string(b.size()) + " of the " + std::to_string(declared) +
                " bytes the BMP header declares";
  }
}

/// The next PNM header number at `pos` (whitespace and '#' comments skipped); -1 when there is none.
long long pnmNumber(std::string_view b, std::size_t* pos) {
  while (*pos < b.size()) {
    const char c = b[*pos];
    if (c == '#') {
      while (*pos < b.size() && b[*pos] != '\n' && b[*pos] != '\r') ++*pos;
    } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++*pos;
    } else {
      break;
    }
  }
  long long v = 0;
  std::size_t digits = 0;
  while (*pos < b.size() && std::isdigit(static_cast<unsigned char>(b[*pos])) != 0 && digits < 12) {
    v = v * 10 + (b[*pos] - '0');
    ++*pos;
    ++digits;
  }
  return digits == 0 ? -1 : v;
}

void parsePnm(std::string_view b, ImageHeader* h) {
  h->format = "PNM";
  const char kind = b[1];
  std::size_t pos = 2;
  const long long w = pnmNumber(b, &pos);
  const long long hh = pnmNumber(b, &pos);
  const long long maxval = (kind == '1' || kind == '4') ? 1 : pnmNumber(b, &pos);
  if (w < 0 || hh < 0 || maxval < 0) {
    h->damage = "truncated: the PNM header is incomplete";
    return;
  }
  h->width = static_cast<int>(std::min<long long>(w, 0x7FFFFFFF));
  h->height = static_cast<int>(std::min<long long>(hh, 0x7FFFFFFF));
  if (kind < '4' || pos >= b.size()) {
    if (kind >= '4' && w > 0 && hh > 0) h->damage = "truncated: no pixel data after the PNM header";
    return;
  }
  ++pos;  // the single whitespace byte before the raster
  const long long per_sample = maxval > 255 ? 2 : 1;
  long long expected = 0;
  if (kind == '4') {
    expected = (w + 7) / 8 * hh;
  } else {
    expected = w * hh * per_sample * (kind == '6' ? 3 : 1);
  }
  const auto have = static_cast<long long>(b.size() - pos);
  if (have < expected) {
    h->damage = "truncated: " + std::to_string(have) + " of the " + std::to_string(expected) +
                " pixel bytes the PNM header declares";
  }
}

void parseTiff(std::string_view b, ImageHeader* h) {
  h->format = "TIFF";
  const bool little = b[0] == 'I';
  const auto u16 = [&](std::size_t at) { return little ? le16(b, at) : be16(b, at); };
  const auto u32 = [&](std::size_t at) { return little ? le32(b, at) : be32(b, at); };
  const std::size_t ifd = u32(4);
  if (ifd + 2 > b.size() || ifd < 8) {
    h->damage = "truncated: no TIFF directory";
    return;
  }
  const std::size_t count = u16(ifd);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t e = ifd + 2 + 12 * i;
    if (e + 12 > b.size()) {
      h->damage = "truncated: the TIFF directory is incomplete";
      return;
    }
    const std::uint32_t tag = u16(e);
    const std::uint32_t type = u16(e + 2);
    const std::uint32_t value = type == 3 ? u16(e + 8) : u32(e + 8);
    if (tag == 256) h->width = clampSide(value);
    if (tag == 257) h->height = clampSide(value);
  }
}

/// Closes a file descriptor at scope exit.
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

}  // namespace

ImageHeader readImageHeader(std::string_view b) {
  ImageHeader h;
  if (b.size() >= 8 && b.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) {
    parsePng(b, &h);
  } else if (b.size() >= 3 && byteAt(b, 0) == 0xFF && byteAt(b, 1) == 0xD8 && byteAt(b, 2) == 0xFF) {
    parseJpeg(b, &h);
  } else if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') {
    parseBmp(b, &h);
  } else if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' &&
             std::isspace(static_cast<unsigned char>(b[2])) != 0) {
    parsePnm(b, &h);
  } else if (b.size() >= 8 && (b.substr(0, 4) == std::string_view("II*\0", 4) ||
                               b.substr(0, 4) == std::string_view("MM\0*", 4))) {
    parseTiff(b, &h);
  }
  return h;
}

std::string readImageBytes(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::string error;
  struct stat st {};
  const int fd = platform::openRegularFile(name, &st, &error);
  if (fd < 0) throw ToolError(error);
  const FdCloser closer{fd};
  if (static_cast<unsigned long long>(st.st_size) > kMaxImageFileBytes) {
    throw ToolError("'" + name + "': " + std::to_string(st.st_size) +
                    " bytes, larger than an image file may be (" + std::to_string(kMaxImageFileBytes >> 20) +
                    " MiB)");
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  while (bytes.size() <= kMaxImageFileBytes) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ToolError("cannot read '" + name + "': " + std::strerror(errno));
    }
    if (n == 0) return bytes;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  throw ToolError("'" + name + "': grew beyond " + std::to_string(kMaxImageFileBytes >> 20) +
                  " MiB while read");
}

LoadedImage loadImage(const std::filesystem::path& path, int max_width, int max_height) {
  const std::string name = path.string();
  const std::string bytes = readImageBytes(path);
  if (bytes.empty()) throw ToolError(name + ": empty file");
  LoadedImage out;
  out.header = readImageHeader(bytes);
  const auto tooLarge = [&](int w, int h) {
    return ToolError(name + ": image too large: " + std::to_string(w) + " x " + std::to_string(h) +
                     ", limit " + std::to_string(max_width) + " x " + std::to_string(max_height));
  };
  if (out.header.width > max_width || out.header.height > max_height) {
    throw tooLarge(out.header.width, out.header.height);
  }
  const auto decode = [&](const std::string& data) {
    try {
      const QuietStderr quiet;
      const cv::Mat encoded(1, static_cast<int>(data.size()), CV_8U, const_cast<char*>(data.data()));
      return cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      throw ToolError(name + ": cannot decode image (" + e.err + ")");
    }
  };
  out.image = decode(bytes);
  if (out.image.empty() && std::string_view(out.header.format) == "PNG" &&
      out.header.damage.rfind("truncated", 0) == 0) {
    out.image = decode(pngWithEnd(bytes));
  }
  if (out.image.empty()) {
    if (!out.header.damage.empty())
      throw ToolError(name + ": cannot decode image (" + out.header.damage + ")");
    throw ToolError(name + ": cannot decode image (corrupt or not in a format OpenCV reads)");
  }
  if (out.image.cols > max_width || out.image.rows > max_height)
    throw tooLarge(out.image.cols, out.image.rows);
  if (!out.header.damage.empty()) {
    out.warnings.push_back(name + ": " + out.header.damage + "; decoded as far as the data goes");
  }
  return out;
}

cv::Mat readImage(const std::filesystem::path& path) {
  return loadImage(path, DetectorLimits::kMaxImageSide, DetectorLimits::kMaxImageSide).image;
}

cv::Mat toGrey(const cv::Mat& image) { return toGrey(image, 16); }

cv::Mat toGrey(const cv::Mat& image, int significant_bits) {
  cv::Mat eight_bit = image;
  if (image.depth() == CV_16U) {
    const int bits = std::clamp(significant_bits, 1, 16);
    const double top = static_cast<double>((1u << bits) - 1u);
    image.convertTo(eight_bit, CV_MAKETYPE(CV_8U, image.channels()), 255.0 / top);
  } else if (image.depth() == CV_32F || image.depth() == CV_64F) {
    image.convertTo(eight_bit, CV_MAKETYPE(CV_8U, image.channels()), 255.0);
  } else if (image.depth() != CV_8U) {
    throw ToolError("unsupported pixel depth " + std::to_string(image.depth()));
  }
  cv::Mat grey;
  switch (eight_bit.channels()) {
    case 1: grey = eight_bit; break;
    case 3: cv::cvtColor(eight_bit, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(eight_bit, grey, cv::COLOR_BGRA2GRAY); break;
    default: throw ToolError("unsupported channel count " + std::to_string(eight_bit.channels()));
  }
  return grey;
}

int significantBitsFromMaximum(const cv::Mat& image) {
  double max_value = 0.0;
  cv::minMaxLoc(image.reshape(1), nullptr, &max_value);
  int bits = 8;
  while (bits < 16 && max_value >= static_cast<double>(1u << bits)) ++bits;
  return bits;
}

cv::Mat toBgr(const cv::Mat& image) {
  cv::Mat eight_bit = image.depth() == CV_8U ? image : toGrey(image);
  cv::Mat bgr;
  switch (eight_bit.channels()) {
    case 1: cv::cvtColor(eight_bit, bgr, cv::COLOR_GRAY2BGR); break;
    case 4: cv::cvtColor(eight_bit, bgr, cv::COLOR_BGRA2BGR); break;
    default: bgr = eight_bit.clone();
  }
  return bgr;
}

ImageView viewOf(const cv::Mat& grey) {
  return {grey.ptr<std::uint8_t>(0), grey.cols, grey.rows, static_cast<std::ptrdiff_t>(grey.step[0])};
}

void writeImage(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(path.extension().string(), image, encoded);
  } catch (const cv::Exception& e) {
    throw ToolError(path.string() + ": cannot write image (" + e.msg + ")");
  }
  if (!ok) throw ToolError(path.string() + ": cannot write image");
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace fidpose::tools
