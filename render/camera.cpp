#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

namespace incise {

namespace {
double rad(double deg) { return deg * std::numbers::pi / 180.0; }
}  // namespace

Camera::Frame Camera::frame() const {
  const double az = rad(azimuthDeg), el = rad(elevationDeg);
  // Direction from target to eye: anterior (-y) at az = 0, turning toward +x (left).
  const glm::dvec3 toEye(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  Frame f;
  f.eye = target + distance * toEye;
  f.forward = -toEye;
  const glm::dvec3 worldUp(0, 0, 1);
  glm::dvec3 right = glm::cross(f.forward, worldUp);
  if (glm::length(right) < 1e-9) right = glm::dvec3(std::cos(az), std::sin(az), 0.0);
  right = glm::normalize(right);
  glm::dvec3 up = glm::cross(right, f.forward);
  const double r = rad(rollDeg);
  f.right = std::cos(r) * right + std::sin(r) * up;
  f.up = -std::sin(r) * right + std::cos(r) * up;
  return f;
}

void Camera::ray(double px, double py, int width, int height, glm::dvec3& origin, glm::dvec3& dir) const {
  const Frame f = frame();
  const double aspect = double(width) / double(height);
  const double nx = 2.0 * (px + 0.5) / width - 1.0;
  const double ny = 1.0 - 2.0 * (py + 0.5) / height;
  if (projection == Projection::Perspective) {
    const double t = std::tan(rad(fovYDeg) * 0.5);
    origin = f.eye;
    dir = glm::normalize(f.forward + nx * t * aspect * f.right + ny * t * f.up);
  } else {
    origin = f.eye + nx * 0.5 * orthoHeight * aspect * f.right + ny * 0.5 * orthoHeight * f.up;
    dir = f.forward;
  }
}

glm::dmat4 Camera::view() const {
  const Frame f = frame();
  return glm::lookAt(f.eye, f.eye + f.forward, f.up);
}

glm::dmat4 Camera::projectionMatrix(double aspect) const {
  if (projection == Projection::Perspective) return glm::perspective(rad(fovYDeg), aspect, nearMm, farMm);
  const double h = 0.5 * orthoHeight, w = h * aspect;
  return glm::ortho(-w, w, -h, h, nearMm, farMm);
}

double Camera::nearT(const glm::dvec3& dir) const {
  const Frame f = frame();
  return nearMm / glm::dot(dir, f.forward);
}

double Camera::windowDepth(double z) const {
  if (projection == Projection::Perspective) return (farMm / (farMm - nearMm)) * (1.0 - nearMm / z);
  return (z - nearMm) / (farMm - nearMm);
}

double Camera::eyeDepth(double d) const {
  if (projection == Projection::Perspective) return nearMm * farMm / (farMm - d * (farMm - nearMm));
  return nearMm + d * (farMm - nearMm);
}

Camera Camera::framing(const glm::dvec3& centre, double diagonalMm, double azimuth, double elevation) {
  Camera c;
  c.target = centre;
  c.azimuthDeg = azimuth;
  c.elevationDeg = elevation;
  c.fovYDeg = 30.0;
  c.distance = 0.5 * diagonalMm / std::sin(rad(c.fovYDeg) * 0.5) * 1.05;
  c.orthoHeight = diagonalMm * 1.05;
  c.nearMm = std::max(1.0, c.distance - diagonalMm);
  c.farMm = c.distance + diagonalMm;
  return c;
}

void Camera::fit(const std::vector<glm::dvec3>& points, double aspect, double fill, Keep keep) {
  if (points.empty()) return;
  const Frame f = frame();  // the basis depends on the angles and roll only
  glm::dvec3 lo(1e300), hi(-1e300), mean(0.0);
  for (const auto& p : points) mean += p / double(points.size());
  // View coordinates relative to `origin`: x right, y up, z forward.
  auto view = [&](const glm::dvec3& p, const glm::dvec3& origin) {
    const glm::dvec3 r = p - origin;
    return glm::dvec3(glm::dot(r, f.right), glm::dot(r, f.up), glm::dot(r, f.forward));
  };
  for (const auto& p : points) {
    lo = glm::min(lo, view(p, mean));
    hi = glm::max(hi, view(p, mean));
  }
  const double span = std::max(glm::length(hi - lo), 1e-6);
  if (projection == Projection::Perspective) {
    const double ty = fill * std::tan(rad(fovYDeg) * 0.5), tx = ty * aspect;
    if (!keep.target && !keep.distance) {
      // Tightest eye (ex, ey, ez) in view coordinates: every point within the frustum
      // |x - ex| <= tx (z - ez), |y - ey| <= ty (z - ez); per axis the two sides meet.
      double ax = -1e300, bx = -1e300, ay = -1e300, by = -1e300;
      for (const auto& p : points) {
        const glm::dvec3 v = view(p, mean);
        ax = std::max(ax, v.x - tx * v.z);
        bx = std::max(bx, -v.x - tx * v.z);
        ay = std::max(ay, v.y - ty * v.z);
        by = std::max(by, -v.y - ty * v.z);
      }
      const double ezx = -(ax + bx) / (2.0 * tx), ezy = -(ay + by) / (2.0 * ty);
      const double ez = std::min(ezx, ezy);
      target = mean + 0.5 * (ax - bx) * f.right + 0.5 * (ay - by) * f.up;
      distance = std::max(-ez, 1e-3);
    } else if (keep.target && !keep.distance) {
      double d = 1e-3;
      for (const auto& p : points) {
        const glm::dvec3 v = view(p, target);
        d = std::max(d, std::max(std::abs(v.x) / tx, std::abs(v.y) / ty) - v.z);
      }
      distance = d;
    } else if (!keep.target) {
      target = mean + 0.5 * (lo.x + hi.x) * f.right + 0.5 * (lo.y + hi.y) * f.up;
    }
  } else {
    if (!keep.target) target = mean + 0.5 * (lo.x + hi.x) * f.right + 0.5 * (lo.y + hi.y) * f.up;
    if (!keep.orthoHeight) {
      double hx = 0.0, hy = 0.0;
      for (const auto& p : points) {
        const glm::dvec3 v = view(p, target);
        hx = std::max(hx, std::abs(v.x));
        hy = std::max(hy, std::abs(v.y));
      }
      orthoHeight = std::max(2.0 * std::max(hy, hx / aspect) / fill, 1e-3);
    }
    if (!keep.distance) {
      double zmin = 1e300;
      for (const auto& p : points) zmin = std::min(zmin, view(p, target).z);
      distance = std::max(-zmin, 0.0) + 0.1 * span + 1.0;  // the eye in front of every point
    }
  }
  if (!keep.nearFar) {
    double dmin = 1e300, dmax = -1e300;
    const glm::dvec3 eye = frame().eye;
    for (const auto& p : points) {
      const double d = glm::dot(p - eye, f.forward);
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    nearMm = std::max(0.1, dmin - 0.05 * span - 1.0);
    farMm = std::max(nearMm + 1.0, dmax + 0.05 * span + 1.0);
  }
}

}  // namespace incise
