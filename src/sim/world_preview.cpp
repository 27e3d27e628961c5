#include "active_hpe/sim/world_preview.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {

cv::Mat renderTopView(const WorldDescription& world, double pixels_per_metre) {
  if (!(pixels_per_metre > 0.0)) {
    throw std::invalid_argument("renderTopView: pixels_per_metre must be > 0, got " + std::to_string(pixels_per_metre));
  }
  const double margin = 1.0;
  const double half_x = 0.5 * world.ground_size_x + margin, half_y = 0.5 * world.ground_size_y + margin;
  const int width = static_cast<int>(std::ceil(2.0 * half_x * pixels_per_metre));
  const int height = static_cast<int>(std::ceil(2.0 * half_y * pixels_per_metre));
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(170, 205, 180));
  auto pixel = [&](const Eigen::Vector2d& p) {  // +x right, +y up
    return cv::Point(static_cast<int>(std::lround((p.x() + half_x) * pixels_per_metre)),
                     static_cast<int>(std::lround((half_y - p.y()) * pixels_per_metre)));
  };
  auto length = [&](double metres) { return std::max(1, static_cast<int>(std::lround(metres * pixels_per_metre))); };

  for (double x = -5.0 * std::floor(half_x / 5.0); x <= half_x; x += 5.0) {
    cv::line(image, pixel({x, -half_y}), pixel({x, half_y}), cv::Scalar(150, 185, 160), 1);
  }
  for (double y = -5.0 * std::floor(half_y / 5.0); y <= half_y; y += 5.0) {
    cv::line(image, pixel({-half_x, y}), pixel({half_x, y}), cv::Scalar(150, 185, 160), 1);
  }
  cv::rectangle(image, pixel({-0.5 * world.ground_size_x, 0.5 * world.ground_size_y}),
                pixel({0.5 * world.ground_size_x, -0.5 * world.ground_size_y}), cv::Scalar(90, 120, 100), 1);

  const Eigen::Vector2d person = world.person_start.head<2>();
  if (world.path_half_width > 0.0) {
    cv::line(image, pixel(world.person_path_start), pixel(world.person_path_end), cv::Scalar(190, 225, 235),
             length(2.0 * world.path_half_width));
  }
  cv::circle(image, pixel(person), length(world.clearing_radius), cv::Scalar(190, 225, 235), cv::FILLED);

  // Canopies blended over the ground, then trunks on top.
  cv::Mat canopies = image.clone();
  for (const Canopy& c : world.canopies) {
    cv::circle(canopies, pixel(c.center.head<2>()), length(c.radius), cv::Scalar(40, 110, 40), cv::FILLED, cv::LINE_AA);
  }
  cv::addWeighted(canopies, 0.5, image, 0.5, 0.0, image);
  for (const Trunk& t : world.trunks) {
    cv::circle(image, pixel(t.center), length(t.radius), cv::Scalar(30, 60, 110), cv::FILLED, cv::LINE_AA);
  }

  auto arrow = [&](const Eigen::Vector2d& from, double yaw, const cv::Scalar& colour) {
    cv::circle(image, pixel(from), length(0.3), colour, cv::FILLED, cv::LINE_AA);
    cv::arrowedLine(image, pixel(from), pixel(from + 1.2 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw))), colour, 2,
                    cv::LINE_AA, 0, 0.3);
  };
  arrow(person, world.person_start.z(), cv::Scalar(40, 40, 220));
  arrow(world.drone_start.head<2>(), world.drone_start[3], cv::Scalar(200, 90, 20));
  return image;
}

}  // namespace active_hpe::sim
