#include "engine/NewtonSolver.h"

#include <cmath>
#include <limits>

namespace trochlea {

namespace {

double scaledNorm(const Eigen::VectorXd& r, const Eigen::VectorXd& rs) {
    double m = 0;
    for (Eigen::Index i = 0; i < r.size(); ++i) {
        const double v = std::abs(r[i] / rs[i]);
        if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
        m = std::max(m, v);
    }
    return m;
}

double merit(const Eigen::VectorXd& r, const Eigen::VectorXd& rs) {
    return 0.5 * r.cwiseQuotient(rs).squaredNorm();
}

// The minimizer of the model 0.5 dy^T A dy + g^T dy over |dy| <= radius (A symmetric positive semi-definite, its
// unconstrained minimizer longer than radius): dy = -(A + mu I)^-1 g with mu > 0 such that |dy| is within
// [0.999, 1] radius, by bisection on mu over A's eigen-decomposition (|dy(mu)| falls with mu, and
// |dy(|g| / radius)| <= radius).
Eigen::VectorXd trustRegionStep(const Eigen::MatrixXd& A, const Eigen::VectorXd& g, double radius) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
    const Eigen::VectorXd e = es.eigenvalues().cwiseMax(0.0);
    const Eigen::VectorXd b = es.eigenvectors().transpose() * g;
    const auto length = [&](double mu) {
        double s = 0;
        for (Eigen::Index i = 0; i < b.size(); ++i) s += (b[i] / (e[i] + mu)) * (b[i] / (e[i] + mu));
        return std::sqrt(s);
    };
    double lo = 0, hi = g.norm() / radius;
    for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double l = length(mid);
        if (l > radius) {
            lo = mid;
        } else {
            hi = mid;
            if (l >= 0.999 * radius) break;
        }
    }
    return -(es.eigenvectors() * b.cwiseQuotient((e.array() + hi).matrix()));
}

}  // namespace

NewtonResult solveNewton(const ResidualFunction& residual, const Eigen::VectorXd& x0, const NewtonOptions& opt) {
    const Eigen::Index n = x0.size();
    const Eigen::VectorXd xs = opt.x_scale.size() == n ? opt.x_scale : Eigen::VectorXd::Ones(n);
    const Eigen::VectorXd rs = opt.r_scale.size() == n ? opt.r_scale : Eigen::VectorXd::Ones(n);

    NewtonResult res;
    Eigen::VectorXd x = x0, r(n), rTrial(n), rPert(n);
    residual(x, r);
    res.evaluations = 1;
    double norm = scaledNorm(r, rs);
    double phi = merit(r, rs);
    res.x = x;
    res.residual_norm = norm;
    if (!std::isfinite(norm)) {
        res.message = "residual is not finite at the initial guess";
        return res;
    }

    const bool broyden = opt.jacobian == NewtonJacobian::Broyden;
    const bool trustRegion = opt.step_limit == NewtonStepLimit::TrustRegion;
    Eigen::MatrixXd J(n, n);  // scaled Jacobian: d(r/rs)/d(x/xs)
    double lambda = 1e-8;     // Levenberg-Marquardt damping, relative to diag(J^T J)
    bool needJacobian = true; // forward differences at x before the next step
    bool fresh = false;       // J is the forward-difference Jacobian at x (always so without Broyden)
    if (broyden && opt.initial_jacobian.rows() == n && opt.initial_jacobian.cols() == n &&
        opt.initial_jacobian.allFinite()) {
        J = opt.initial_jacobian;
        needJacobian = false;
    }
    bool haveJacobian = !needJacobian;
    for (int it = 0; it < opt.max_iterations; ++it) {
        if (norm < opt.tolerance) {
            res.converged = true;
            res.message = "converged";
            break;
        }
        res.iterations = it + 1;
        if (needJacobian) {
            for (Eigen::Index j = 0; j < n; ++j) {
                const double h = opt.fd_relative_step * xs[j];
                Eigen::VectorXd xp = x;
                xp[j] += h;
                residual(xp, rPert);
                ++res.evaluations;
                J.col(j) = (rPert - r).cwiseQuotient(rs) * (xs[j] / h);
            }
            ++res.jacobians;
            haveJacobian = true;
            needJacobian = false;
            fresh = true;
        }
        if (opt.step_tolerance > 0) {
            const Eigen::VectorXd dyNewton = J.fullPivLu().solve(-r.cwiseQuotient(rs));
            if (dyNewton.allFinite() && dyNewton.cwiseAbs().maxCoeff() < opt.step_tolerance) {
                if (!fresh) {  // an updated Jacobian's prediction: judged again with forward differences
                    needJacobian = true;
                    continue;
                }
                res.converged = true;
                res.message = "converged (predicted correction below the step tolerance)";
                break;
            }
        }
        const Eigen::VectorXd g = J.transpose() * r.cwiseQuotient(rs);
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        bool accepted = false, stale = false;
        double radius = opt.max_step;  // this iteration's step limit (halved after rejections)
        for (int tries = 0; tries < 30 && !accepted; ++tries) {
            Eigen::MatrixXd A = JtJ;
            for (Eigen::Index i = 0; i < n; ++i) A(i, i) += lambda * std::max(JtJ(i, i), 1e-12);
            Eigen::VectorXd dy = A.ldlt().solve(-g);
            if (!dy.allFinite()) {
                lambda = std::max(lambda * 10, 1e-6);
                continue;
            }
            if (trustRegion && dy.norm() > radius) dy = trustRegionStep(A, g, radius);
            const double len = dy.norm();
            if (len > radius) dy *= radius / len;
            const Eigen::VectorXd xTrial = x + dy.cwiseProduct(xs);
            residual(xTrial, rTrial);
            ++res.evaluations;
            const double phiTrial = merit(rTrial, rs);
            if (std::isfinite(phiTrial) && phiTrial < phi) {
                const double normTrial = scaledNorm(rTrial, rs);
                if (broyden) {
                    const Eigen::VectorXd dr = (rTrial - r).cwiseQuotient(rs);
                    J += (dr - J * dy) * (dy.transpose() / dy.squaredNorm());
                    fresh = false;
                    needJacobian = normTrial > opt.broyden_refresh_ratio * norm;
                } else {
                    needJacobian = true;
                }
                x = xTrial;
                r = rTrial;
                phi = phiTrial;
                norm = normTrial;
                lambda = std::max(lambda * 0.1, 1e-12);
                accepted = true;
            } else if (!fresh) {  // an updated Jacobian led astray: refresh it before damping the step more
                stale = true;
                break;
            } else {
                lambda = std::max(lambda * 10, 1e-6);
                if (opt.halve_after_rejection) radius = std::min(radius, 0.5 * dy.norm());
            }
        }
        if (norm < res.residual_norm) {
            res.residual_norm = norm;
            res.x = x;
        }
        if (stale) {
            needJacobian = true;
            continue;
        }
        if (!accepted) {
            res.message = "no step reduces the residual (local minimum of the residual norm)";
            break;
        }
    }
    if (haveJacobian) res.jacobian = J;  // empty when none was computed or given
    if (norm < res.residual_norm || res.converged) {
        res.residual_norm = norm;
        res.x = x;
    }
    if (!res.converged && norm < opt.tolerance) {
        res.converged = true;
        res.message = "converged";
    }
    if (!res.converged && res.message.empty()) res.message = "iteration limit reached";
    return res;
}

}  // namespace trochlea
