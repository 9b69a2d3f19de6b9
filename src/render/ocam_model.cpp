#include "wall_building/render/ocam_model.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/QR>

namespace wall_building
{
namespace render
{
namespace
{
double horner(const std::vector<double>& c, double x)
{
  double v = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it)
    v = v * x + *it;
  return v;
}

void require(bool ok, const std::string& what)
{
  if (!ok)
    throw std::invalid_argument("OCam model: " + what);
}

/// Sensor radius range [0, r_max] whose theta reaches theta_max; checks monotonicity.
double radiusForTheta(const OcamParams& p, double theta_max)
{
  const double diag = std::hypot(p.width, p.height);
  double prev = -M_PI / 2;
  for (double r = 0.5; r < 3.0 * diag; r += 0.5)
  {
    const double t = std::atan(horner(p.pol, r) / r);
    if (t <= prev)
      throw std::runtime_error("OCam model: pol is not monotonic at r = " + std::to_string(r) + " px");
    if (t >= theta_max)
      return r;
    prev = t;
  }
  throw std::runtime_error("OCam model: pol never reaches the field of view edge within 3 image diagonals");
}
}  // namespace

OcamModel::OcamModel(const OcamParams& p) : p_(p)
{
  require(p_.pol.size() >= 2 && p_.pol.size() <= 32, "pol needs 2..32 coefficients");
  require(p_.pol[0] < 0, "pol[0] must be < 0 (the camera looks along -z)");
  require(p_.width > 0 && p_.height > 0, "width and height must be > 0");
  require(std::isfinite(p_.xc) && std::isfinite(p_.yc) && std::isfinite(p_.c) && std::isfinite(p_.d) &&
              std::isfinite(p_.e),
          "xc, yc, c, d, e must be finite");
  require(std::abs(p_.c - p_.d * p_.e) > 1e-9, "c - d e must not be 0");
  require(p_.fov_deg > 0 && p_.fov_deg < 360, "fov_deg must be in (0, 360)");
  for (double v : p_.pol)
    require(std::isfinite(v), "pol must be finite");
  for (double v : p_.invpol)
    require(std::isfinite(v), "invpol must be finite");
  max_angle_ = 0.5 * p_.fov_deg * M_PI / 180.0;
  if (p_.invpol.empty())
    p_.invpol = fitInverse(p_);
}

double OcamModel::theta(double r) const
{
  return r > 0 ? std::atan(horner(p_.pol, r) / r) : -M_PI / 2;
}

Eigen::Vector3d OcamModel::pixelToRay(double row, double col) const
{
  const double invdet = 1.0 / (p_.c - p_.d * p_.e);
  const double dr = row - p_.xc, dc = col - p_.yc;
  const double xp = invdet * (dr - p_.d * dc);
  const double yp = invdet * (-p_.e * dr + p_.c * dc);
  const double zp = horner(p_.pol, std::hypot(xp, yp));
  return Eigen::Vector3d(yp, xp, -zp).normalized();
}

bool OcamModel::rayToPixel(const Eigen::Vector3d& p, double& row, double& col) const
{
  if (std::atan2(p.head<2>().norm(), p.z()) > max_angle_)
    return false;
  return project(p, row, col);
}

bool OcamModel::project(const Eigen::Vector3d& p, double& row, double& col) const
{
  const double x = p.y(), y = p.x(), z = -p.z();  // OCam frame
  const double norm = std::hypot(x, y);
  if (norm <= 0)
  {
    if (p.z() <= 0)
      return false;
    row = p_.xc;
    col = p_.yc;
    return true;
  }
  const double rho = horner(p_.invpol, std::atan(z / norm));
  const double xs = x / norm * rho, ys = y / norm * rho;
  row = xs * p_.c + ys * p_.d + p_.xc;
  col = xs * p_.e + ys + p_.yc;
  return true;
}

double OcamModel::offAxisAngle(double row, double col) const
{
  const Eigen::Vector3d r = pixelToRay(row, col);
  return std::atan2(r.head<2>().norm(), r.z());
}

double OcamModel::roundTripError(int step) const
{
  double worst = 0.0;
  for (int r = 0; r < p_.height; r += step)
    for (int c = 0; c < p_.width; c += step)
    {
      const Eigen::Vector3d ray = pixelToRay(r, c);
      double rr, cc;
      if (!rayToPixel(ray, rr, cc))
        continue;
      worst = std::max(worst, std::hypot(rr - r, cc - c));
    }
  return worst;
}

std::vector<double> OcamModel::fitInverse(const OcamParams& p, double tol, int max_degree)
{
  // Fit up to 2 deg beyond the field of view, so that box outlines just outside still project.
  const double theta_max = 0.5 * p.fov_deg * M_PI / 180.0 + 2.0 * M_PI / 180.0 - M_PI / 2;
  const double r_max = radiusForTheta(p, theta_max);
  const int n = 2000;
  Eigen::VectorXd th(n), rr(n);
  for (int i = 0; i < n; ++i)
  {
    const double r = r_max * i / (n - 1);
    rr(i) = r;
    th(i) = r > 0 ? std::atan(horner(p.pol, r) / r) : -M_PI / 2;
  }
  std::vector<double> best;
  double best_err = INFINITY;
  for (int deg = 4; deg <= max_degree; ++deg)
  {
    Eigen::MatrixXd A(n, deg + 1);
    for (int i = 0; i < n; ++i)
    {
      double v = 1.0;
      for (int k = 0; k <= deg; ++k, v *= th(i))
        A(i, k) = v;
    }
    const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(rr);
    std::vector<double> c(coef.data(), coef.data() + coef.size());
    double err = 0.0;
    for (int i = 0; i < n; ++i)
      err = std::max(err, std::abs(horner(c, th(i)) - rr(i)));
    if (err < best_err)
    {
      best_err = err;
      best = c;
    }
    if (err < tol)
      break;
  }
  return best;
}

std::vector<double> OcamModel::toVector() const
{
  std::vector<double> D = { p_.xc, p_.yc, p_.c, p_.d, p_.e, double(p_.pol.size()) };
  D.insert(D.end(), p_.pol.begin(), p_.pol.end());
  D.push_back(double(p_.invpol.size()));
  D.insert(D.end(), p_.invpol.begin(), p_.invpol.end());
  return D;
}

OcamParams OcamModel::fromVector(const std::vector<double>& D, int width, int height, double fov_deg)
{
  require(D.size() >= 7, "D too short");
  OcamParams p;
  p.xc = D[0];
  p.yc = D[1];
  p.c = D[2];
  p.d = D[3];
  p.e = D[4];
  const size_t np = static_cast<size_t>(D[5]);
  require(D.size() >= 7 + np, "D too short for pol");
  p.pol.assign(D.begin() + 6, D.begin() + 6 + np);
  const size_t ni = static_cast<size_t>(D[6 + np]);
  require(D.size() == 7 + np + ni, "D has the wrong length for invpol");
  p.invpol.assign(D.begin() + 7 + np, D.end());
  p.width = width;
  p.height = height;
  p.fov_deg = fov_deg;
  return p;
}

}  // namespace render
}  // namespace wall_building
