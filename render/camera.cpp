#include "render/camera.h"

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
  if (projection == Projection::Perspective)
    return glm::perspective(rad(fovYDeg), aspect, nearMm, farMm);
  const double h = 0.5 * orthoHeight, w = h * aspect;
  return glm::ortho(-w, w, -h, h, nearMm, farMm);
}

double Camera::nearT(const glm::dvec3& dir) const {
  const Frame f = frame();
  return nearMm / glm::dot(dir, f.forward);
}

double Camera::windowDepth(double z) const {
  if (projection == Projection::Perspective)
    return (farMm / (farMm - nearMm)) * (1.0 - nearMm / z);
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

}  // namespace incise
