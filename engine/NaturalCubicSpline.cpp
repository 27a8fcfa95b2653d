#include "engine/NaturalCubicSpline.h"

#include "engine/Error.h"

#include <algorithm>

namespace trochlea {

NaturalCubicSpline::NaturalCubicSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
    if (x_.size() != y_.size()) throw InputError("NaturalCubicSpline: x and y differ in size");
    for (std::size_t i = 1; i < x_.size(); ++i)
        if (!(x_[i] > x_[i - 1])) throw InputError("NaturalCubicSpline: x must be strictly increasing");
    const std::size_t n = x_.size();
    if (n < 3) return;
    // Tridiagonal system for the interior second derivatives (Thomas algorithm), m_0 = m_{n-1} = 0.
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
        const double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
        const double r = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
        const double den = b - a * c[i - 1];
        c[i] = cc / den;
        d[i] = (r - a * d[i - 1]) / den;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
        m_[i] = d[i] - c[i] * m_[i + 1];
        if (i == 1) break;
    }
}

double NaturalCubicSpline::valueAt(double x) const {
    const std::size_t n = x_.size();
    if (n == 0) return 0;
    if (n == 1) return y_[0];
    if (x <= x_.front()) return y_.front() + slopeAt(x_.front()) * (x - x_.front());
    if (x >= x_.back()) return y_.back() + slopeAt(x_.back()) * (x - x_.back());
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
    const double h = x_[i + 1] - x_[i], A = (x_[i + 1] - x) / h, B = (x - x_[i]) / h;
    return A * y_[i] + B * y_[i + 1] + ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6;
}

double NaturalCubicSpline::slopeAt(double x) const {
    const std::size_t n = x_.size();
    if (n < 2) return 0;
    const double xc = std::clamp(x, x_.front(), x_.back());
    std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), xc) - x_.begin());
    i = std::min(std::max<std::size_t>(i, 1), n - 1) - 1;
    const double h = x_[i + 1] - x_[i], A = (x_[i + 1] - xc) / h, B = (xc - x_[i]) / h;
    return (y_[i + 1] - y_[i]) / h + (-(3 * A * A - 1) * m_[i] + (3 * B * B - 1) * m_[i + 1]) * h / 6;
}

}  // namespace trochlea
