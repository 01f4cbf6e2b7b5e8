// PNG reading for ros_map.h through libpng. map_server (ROS 1) loads its
// image with SDL_image, which hands over 8-bit samples: 16-bit samples cut
// to their high byte, grey below 8 bits widened, palettes expanded; the
// transforms below do the same, so the rules in ros_map.h see what
// map_server sees.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "strata/core/error.h"
#include "strata/world/ros_map.h"

namespace strata {
namespace {

constexpr std::size_t kSignatureBytes = 8;

// libpng reports errors through a callback that must not return: it records
// the message here and jumps back to the setjmp in decode().
struct ErrorState {
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message ? message : "unknown error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {
  // Ancillary-chunk complaints (an odd iCCP profile) do not change the pixels.
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

enum class DecodeStatus { kOk, kLibpngError, kTooLarge };

// No object with a destructor is created in this frame, which longjmp may
// leave: the image lives in the caller, the message in `errors`.
DecodeStatus decode(png_structp png, png_infop info, std::FILE* file, PngImage& image) {
  if (setjmp(png_jmpbuf(png))) return DecodeStatus::kLibpngError;
  png_init_io(png, file);
  png_set_sig_bytes(png, static_cast<int>(kSignatureBytes));
  png_read_info(png, info);
  image.width = static_cast<int>(std::min<png_uint_32>(png_get_image_width(png, info), 1u << 30));
  image.height = static_cast<int>(std::min<png_uint_32>(png_get_image_height(png, info), 1u << 30));
  image.bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  image.palette = color_type == PNG_COLOR_TYPE_PALETTE;
  if (image.width > kMaxGridSide || image.height > kMaxGridSide ||
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) >
          kMaxGridCells) {
    return DecodeStatus::kTooLarge;
  }
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && image.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (image.bit_depth == 16) png_set_strip_16(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image.channels = png_get_channels(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  if (row_bytes != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels))
    png_error(png, "unexpected row layout after the 8-bit transforms");
  image.samples.resize(row_bytes * static_cast<std::size_t>(image.height));
  for (int pass = 0; pass < passes; ++pass) {
    for (int row = 0; row < image.height; ++row) {
      png_read_row(png, image.samples.data() + row_bytes * static_cast<std::size_t>(row), nullptr);
    }
  }
  return DecodeStatus::kOk;
}

}  // namespace

bool is_png_file(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) return false;
  unsigned char signature[kSignatureBytes];
  return std::fread(signature, 1, kSignatureBytes, file.get()) == kSignatureBytes &&
         png_sig_cmp(signature, 0, kSignatureBytes) == 0;
}

PngImage read_png(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) throw InputError({path}, "image", std::string("cannot open: ") + std::strerror(errno));
  unsigned char signature[kSignatureBytes];
  if (std::fread(signature, 1, kSignatureBytes, file.get()) != kSignatureBytes ||
      png_sig_cmp(signature, 0, kSignatureBytes) != 0) {
    throw InputError({path, 1, 1}, "image", "not a PNG image: the 8-byte PNG signature is missing");
  }
  ErrorState errors;
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, on_png_error, on_png_warning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.png == nullptr || s.info == nullptr) throw std::bad_alloc();
  PngImage image;
  switch (decode(s.png, s.info, file.get(), image)) {
    case DecodeStatus::kOk:
      return image;
    case DecodeStatus::kTooLarge:
      throw InputError({path}, "image",
                       std::to_string(image.width) + " x " + std::to_string(image.height) +
                           " pixels is above the cap of " +
                           (image.width > kMaxGridSide || image.height > kMaxGridSide
                                ? std::to_string(kMaxGridSide) + " per side"
                                : std::to_string(kMaxGridCells) + " cells"));
    case DecodeStatus::kLibpngError:
      break;
  }
  // libpng's reader says only this when the file ends before the image does.
  const bool cut = std::strcmp(errors.message, "Read Error") == 0;
  throw InputError(
      {path}, "image",
      std::string("unreadable PNG image: ") +
          (cut ? "the file ends before the image data does (libpng: Read Error)" : errors.message));
}

}  // namespace strata
