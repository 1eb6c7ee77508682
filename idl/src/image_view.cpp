#include "canopy/msgs/image_view.hpp"

#include <map>
#include <stdexcept>

#include "canopy/msgs/introspection.hpp"

namespace canopy::msgs {

std::optional<std::size_t> bytes_per_pixel(const std::string& encoding) {
  static const std::map<std::string, std::size_t> sizes = {
      {"mono8", 1}, {"8UC1", 1},  {"mono16", 2}, {"16UC1", 2}, {"rgb8", 3},  {"bgr8", 3},  {"8UC3", 3},
      {"rgba8", 4}, {"bgra8", 4}, {"32FC1", 4},  {"32SC1", 4}, {"64FC1", 8}, {"16SC1", 2}, {"32FC3", 12}};
  const auto it = sizes.find(encoding);
  return it == sizes.end() ? std::nullopt : std::optional<std::size_t>(it->second);
}

std::string check_image(const sensor_msgs::msg::Image& image) {
  const auto bpp = bytes_per_pixel(image.encoding());
  if (!bpp) return "unknown encoding '" + image.encoding() + "'";
  if (image.step() < image.width() * *bpp) {
    return "step " + std::to_string(image.step()) + " is less than width " + std::to_string(image.width()) +
           " × " + std::to_string(*bpp) + " bytes per pixel (" + image.encoding() + ")";
  }
  const std::size_t expected = static_cast<std::size_t>(image.step()) * image.height();
  if (image.data().size() != expected) {
    return "data has " + std::to_string(image.data().size()) +
           " bytes, step × height = " + std::to_string(expected);
  }
  return {};
}

std::string validate_image(const sensor_msgs::msg::Image& image, const std::string& path) {
  const std::string problem = check_image(image);
  return problem.empty() ? problem
                         : "image '" + (path.empty() ? std::string("(message)") : path) + "': " + problem;
}

template <class Pixel>
ImageView<Pixel>::ImageView(const sensor_msgs::msg::Image& image, const std::string& expected_encoding)
    : data_(image.data().data()), width_(image.width()), height_(image.height()), step_(image.step()) {
  if (image.encoding() != expected_encoding) {
    throw std::invalid_argument("image encoding is '" + image.encoding() + "', expected '" +
                                expected_encoding + "'");
  }
  if (const std::string problem = check_image(image); !problem.empty()) throw std::invalid_argument(problem);
  if (*bytes_per_pixel(image.encoding()) != sizeof(Pixel)) {
    throw std::invalid_argument("pixel type of " + std::to_string(sizeof(Pixel)) + " bytes does not match '" +
                                image.encoding() + "'");
  }
}

template class ImageView<std::uint8_t>;
template class ImageView<std::uint16_t>;
template class ImageView<float>;
template class ImageView<std::array<std::uint8_t, 3>>;

}  // namespace canopy::msgs
