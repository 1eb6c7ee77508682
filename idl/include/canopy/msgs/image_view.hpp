// A checked, typed view of a sensor_msgs/Image's pixels. Construction verifies the
// encoding, that step covers a row, and that data holds step × height bytes, so
// pixel access cannot run off the buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "sensor_msgs/msg/Image.h"

namespace canopy::msgs {

// Bytes per pixel of a ROS image encoding ("mono8" 1, "rgb8" 3, "32FC1" 4, ...), or nullopt.
std::optional<std::size_t> bytes_per_pixel(const std::string& encoding);

template <class Pixel>
class ImageView {
 public:
  // Throws std::invalid_argument when `expected_encoding` differs or the sizes are inconsistent.
  ImageView(const sensor_msgs::msg::Image& image, const std::string& expected_encoding);

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  const Pixel& at(std::uint32_t row, std::uint32_t column) const {
    return *reinterpret_cast<const Pixel*>(data_ + static_cast<std::size_t>(row) * step_ +
                                           column * sizeof(Pixel));
  }
  std::span<const Pixel> row(std::uint32_t r) const {
    return {reinterpret_cast<const Pixel*>(data_ + static_cast<std::size_t>(r) * step_), width_};
  }

 private:
  const std::uint8_t* data_;
  std::uint32_t width_, height_;
  std::size_t step_;
};

// "" when the image's step, encoding and data size are consistent, else the problem.
std::string check_image(const sensor_msgs::msg::Image& image);

}  // namespace canopy::msgs
