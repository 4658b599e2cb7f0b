#include "SwarmEstimator.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace reloki {

namespace {

/// Eigenvalues of the information matrix below this fraction of the largest
/// are directions the observations do not fix.
constexpr double kNullInformation = 1e-9;
/// A board whose share of a free direction is above this is underdetermined.
constexpr double kNullShare = 1e-3;
/// The smallest Levenberg-Marquardt damping, relative to the diagonal: it
/// keeps a free direction where it started rather than drifting.
constexpr double kMinDamping = 1e-9;

Eigen::Matrix3d skew(const Eigen::Vector3d &v)
{
    Eigen::Matrix3d m;
    m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    return m;
}

Eigen::Matrix3d rotationOf(const Eigen::Vector3d &rotationVector)
{
    const double angle = rotationVector.norm();
    if (angle < 1e-15)
        return Eigen::Matrix3d::Identity() + skew(rotationVector);
    return Eigen::AngleAxisd(angle, rotationVector / angle).toRotationMatrix();
}

/// The rotation about z alone nearest to `rotation` (its yaw kept).
Eigen::Matrix3d yawOnly(const Eigen::Matrix3d &rotation)
{
    return Eigen::AngleAxisd(std::atan2(rotation(1, 0), rotation(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

/// The smallest rotation taking unit `from` to unit `to`; with `upright`,
/// the yaw taking from's horizontal part to to's.
Eigen::Matrix3d aligning(const Eigen::Vector3d &from, const Eigen::Vector3d &to, bool upright)
{
    if (upright) {
        const double yaw = std::atan2(to.y(), to.x()) - std::atan2(from.y(), from.x());
        return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

bool finite(const Eigen::MatrixXd &m) { return m.allFinite(); }

/// One observation in the solve: which unknowns it touches and its information.
struct Term {
    const SwarmObservation *observation = nullptr;
    int observer = -1; ///< first parameter of the observer, -1 for the reference
    int target = -1;
    std::uint16_t observerId = 0;
    std::uint16_t targetId = 0;
    Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
    double weight = 1.0;
};

/// One solve: the parameters of the boards linked to the reference, the
/// observations between them, and the reweighted Levenberg-Marquardt.
class SwarmProblem {
public:
    SwarmProblem(const SwarmEstimatorConfig &config, std::map<std::uint16_t, SwarmBoardState> &boards,
                 const std::vector<const SwarmObservation *> &window, const std::vector<std::uint16_t> &linked)
        : m_config(config), m_boards(boards), m_rotationSize(config.upright ? 1 : 3), m_boardSize(3 + m_rotationSize),
          m_rotationBasis(3, m_rotationSize)
    {
        // The rotation's parameters are rotation vectors in the board's frame.
        if (config.upright)
            m_rotationBasis = Eigen::Vector3d::UnitZ();
        else
            m_rotationBasis = Eigen::Matrix3d::Identity();
        for (std::uint16_t id : linked) {
            if (id != config.referenceBoardId) {
                const int at = static_cast<int>(m_index.size()) * m_boardSize;
                m_index[id] = at;
            }
        }
        m_size = static_cast<int>(m_index.size()) * m_boardSize;
        for (const SwarmObservation *o : window) {
            // A target is linked whenever its observer is.
            if (std::find(linked.begin(), linked.end(), o->observerId) != linked.end())
                m_terms.push_back(Term{o, parameterOf(o->observerId), parameterOf(o->targetId), o->observerId,
                                       o->targetId, o->covariance.inverse(), 1.0});
        }
        m_information = Eigen::MatrixXd::Zero(m_size, m_size);
        m_gradient = Eigen::VectorXd::Zero(m_size);
    }

    /// Iterates to the robust minimum: first with Huber's loss alone, then
    /// with the gate too; returns the observations gated out.
    std::size_t minimise()
    {
        std::size_t gated = 0;
        for (const bool gate : {false, true}) {
            double damping = 1e-4;
            for (int iteration = 0; iteration < m_config.maxIterations && m_size > 0; ++iteration) {
                gated = reweight(gate);
                buildNormalEquations();
                if (!step(damping))
                    break;
            }
        }
        gated = reweight(true);
        buildNormalEquations();
        return gated;
    }

    /// The poses at the solution: covariance and free directions from its information.
    std::vector<SwarmPose> poses(double hostTimeS) const;

private:
    int parameterOf(std::uint16_t id) const
    {
        const auto it = m_index.find(id);
        return it == m_index.end() ? -1 : it->second;
    }

    Eigen::Vector3d residualOf(const Term &t, Eigen::Vector3d &predicted) const
    {
        const SwarmBoardState &observer = m_boards.at(t.observerId);
        const SwarmBoardState &target = m_boards.at(t.targetId);
        predicted = observer.rotation.transpose() * (target.position - observer.position);
        return t.observation->positionM - predicted;
    }

    /// Huber's weights, and the gate when asked, at the current solution.
    std::size_t reweight(bool gate)
    {
        std::size_t gated = 0;
        Eigen::Vector3d predicted;
        for (Term &t : m_terms) {
            const Eigen::Vector3d r = residualOf(t, predicted);
            const double distance = std::sqrt(std::max(0.0, r.dot(t.information * r)));
            t.weight = distance <= m_config.huberThreshold ? 1.0 : m_config.huberThreshold / distance;
            if (gate && distance > m_config.gateDistance) {
                t.weight = 0.0;
                ++gated;
            }
        }
        return gated;
    }

    double weightedCost() const
    {
        double cost = 0.0;
        Eigen::Vector3d predicted;
        for (const Term &t : m_terms) {
            const Eigen::Vector3d r = residualOf(t, predicted);
            cost += t.weight * r.dot(t.information * r);
        }
        return cost;
    }

    void buildNormalEquations()
    {
        m_information.setZero();
        m_gradient.setZero();
        Eigen::Vector3d predicted;
        Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(3, 2 * m_boardSize);
        for (const Term &t : m_terms) {
            if (t.weight <= 0.0)
                continue;
            const Eigen::Vector3d r = residualOf(t, predicted);
            const Eigen::Matrix3d rotationT = m_boards.at(t.observerId).rotation.transpose();
            // d predicted / d (observer position, observer rotation, target position).
            jacobian.setZero();
            jacobian.block(0, 0, 3, 3) = -rotationT;
            jacobian.block(0, 3, 3, m_rotationSize) = skew(predicted) * m_rotationBasis;
            jacobian.block(0, m_boardSize, 3, 3) = rotationT;
            const int starts[2] = {t.observer, t.target};
            const int widths[2] = {m_boardSize, 3};
            const Eigen::Matrix3d w = t.weight * t.information;
            for (int i = 0; i < 2; ++i) {
                if (starts[i] < 0)
                    continue;
                const auto ji = jacobian.block(0, i * m_boardSize, 3, widths[i]);
                m_gradient.segment(starts[i], widths[i]) += ji.transpose() * w * r;
                for (int j = 0; j < 2; ++j) {
                    if (starts[j] >= 0)
                        m_information.block(starts[i], starts[j], widths[i], widths[j]) +=
                            ji.transpose() * w * jacobian.block(0, j * m_boardSize, 3, widths[j]);
                }
            }
        }
    }

    void apply(const Eigen::VectorXd &step, double sign)
    {
        for (const auto &[id, at] : m_index) {
            SwarmBoardState &board = m_boards.at(id);
            board.position += sign * step.segment<3>(at);
            board.rotation = board.rotation * rotationOf(sign * m_rotationBasis * step.segment(at + 3, m_rotationSize));
            if (m_config.upright)
                board.rotation = yawOnly(board.rotation);
        }
    }

    /// One damped step that lowers the weighted cost; false when none does
    /// or the step is negligible (converged).
    bool step(double &damping)
    {
        const double before = weightedCost();
        for (int attempt = 0; attempt < 8; ++attempt) {
            Eigen::MatrixXd damped = m_information;
            damped.diagonal() += (damping + kMinDamping) * (m_information.diagonal().array() + 1e-12).matrix();
            const Eigen::VectorXd delta = damped.ldlt().solve(m_gradient);
            if (!delta.allFinite())
                return false;
            apply(delta, 1.0);
            if (weightedCost() <= before) {
                damping = std::max(damping / 4.0, 1e-12);
                return delta.norm() > 1e-12;
            }
            apply(delta, -1.0);
            damping *= 8.0;
        }
        return false;
    }

    const SwarmEstimatorConfig &m_config;
    std::map<std::uint16_t, SwarmBoardState> &m_boards;
    int m_rotationSize;
    int m_boardSize;
    Eigen::Matrix<double, 3, Eigen::Dynamic> m_rotationBasis;
    std::map<std::uint16_t, int> m_index;
    int m_size = 0;
    std::vector<Term> m_terms;
    Eigen::MatrixXd m_information;
    Eigen::VectorXd m_gradient;
};

std::vector<SwarmPose> SwarmProblem::poses(double hostTimeS) const
{
    // Covariance: the pseudo-inverse of the information; a direction of
    // (near) zero information is free, and so is every board it moves.
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(m_size, m_size);
    std::vector<bool> free(static_cast<std::size_t>(m_size), false);
    if (m_size > 0) {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(m_information);
        const double largest = std::max(eigen.eigenvalues().maxCoeff(), std::numeric_limits<double>::min());
        for (int k = 0; k < m_size; ++k) {
            const double value = eigen.eigenvalues()(k);
            const Eigen::VectorXd v = eigen.eigenvectors().col(k);
            if (value > kNullInformation * largest) {
                covariance += v * v.transpose() / value;
                continue;
            }
            for (int p = 0; p < m_size; ++p)
                free[static_cast<std::size_t>(p)] = free[static_cast<std::size_t>(p)] || v(p) * v(p) > kNullShare;
        }
    }
    std::vector<SwarmPose> poses;
    SwarmPose reference;
    reference.hostTimeS = hostTimeS;
    reference.boardId = reference.referenceBoardId = m_config.referenceBoardId;
    reference.status = SwarmStatus::Ok;
    poses.push_back(reference);
    for (const auto &[id, board] : m_boards) {
        if (id == m_config.referenceBoardId)
            continue;
        SwarmPose pose;
        pose.hostTimeS = hostTimeS;
        pose.boardId = id;
        pose.referenceBoardId = m_config.referenceBoardId;
        pose.positionM = board.position;
        pose.orientation = Eigen::Quaterniond(board.rotation).normalized();
        const int at = parameterOf(id);
        if (at < 0) {
            pose.status = SwarmStatus::Unplaced;
            pose.sigmaPositionM = std::numeric_limits<double>::quiet_NaN();
        } else {
            pose.sigmaPositionM = std::sqrt(std::max(0.0, covariance.block<3, 3>(at, at).trace()));
            const auto first = free.begin() + at;
            pose.status = std::any_of(first, first + m_boardSize, [](bool f) { return f; })
                              ? SwarmStatus::Underdetermined
                              : SwarmStatus::Ok;
        }
        poses.push_back(pose);
    }
    return poses;
}

} // namespace

SwarmEstimator::SwarmEstimator(const SwarmEstimatorConfig &config) : m_config(config)
{
    m_boards[m_config.referenceBoardId].initialised = true;
}

bool SwarmEstimator::add(const SwarmObservation &observation)
{
    if (observation.observerId == observation.targetId || !std::isfinite(observation.hostTimeS) ||
        !finite(observation.positionM) || !finite(observation.covariance) || observation.positionM.norm() <= 0.0)
        return false;
    const Eigen::LLT<Eigen::Matrix3d> llt(observation.covariance);
    if (llt.info() != Eigen::Success || !observation.covariance.isApprox(observation.covariance.transpose()))
        return false;
    m_observations[{observation.observerId, observation.targetId}].push_back(observation);
    for (std::uint16_t id : {observation.observerId, observation.targetId}) {
        SwarmBoardState &board = m_boards[id];
        board.lastSeenS = std::max(board.lastSeenS, observation.hostTimeS);
    }
    return true;
}

std::vector<std::uint16_t> SwarmEstimator::boards() const
{
    std::vector<std::uint16_t> ids{m_config.referenceBoardId};
    for (const auto &[id, board] : m_boards) {
        if (id != m_config.referenceBoardId)
            ids.push_back(id);
    }
    return ids;
}

void SwarmEstimator::forget(double hostTimeS)
{
    const double oldest = hostTimeS - m_config.windowS;
    for (auto it = m_observations.begin(); it != m_observations.end();) {
        std::deque<SwarmObservation> &pair = it->second;
        while (!pair.empty() && pair.front().hostTimeS < oldest)
            pair.pop_front();
        it = pair.empty() ? m_observations.erase(it) : std::next(it);
    }
    for (auto it = m_boards.begin(); it != m_boards.end();) {
        const bool gone =
            it->first != m_config.referenceBoardId && it->second.lastSeenS < hostTimeS - m_config.forgetAfterS;
        it = gone ? m_boards.erase(it) : std::next(it);
    }
}

std::vector<std::uint16_t> SwarmEstimator::linkedToReference(const std::vector<const SwarmObservation *> &window) const
{
    std::vector<std::uint16_t> linked{m_config.referenceBoardId};
    std::set<std::uint16_t> reached{m_config.referenceBoardId};
    for (std::size_t next = 0; next < linked.size(); ++next) {
        for (const SwarmObservation *o : window) {
            for (const auto &[from, to] :
                 {std::pair{o->observerId, o->targetId}, std::pair{o->targetId, o->observerId}}) {
                if (from == linked[next] && reached.insert(to).second)
                    linked.push_back(to);
            }
        }
    }
    return linked;
}

void SwarmEstimator::initialise(const std::vector<const SwarmObservation *> &window,
                                const std::vector<std::uint16_t> &linked)
{
    // In the order the boards were reached, each from a board placed before it.
    for (std::uint16_t id : linked) {
        SwarmBoardState &board = m_boards[id];
        if (board.initialised)
            continue;
        const SwarmObservation *seen = nullptr;   // a placed board's observation of this one
        const SwarmObservation *seeing = nullptr; // this board's observation of a placed one
        for (const SwarmObservation *o : window) {
            if (o->targetId == id && m_boards[o->observerId].initialised)
                seen = o;
            if (o->observerId == id && m_boards[o->targetId].initialised)
                seeing = o;
        }
        if (seen) {
            const SwarmBoardState &observer = m_boards[seen->observerId];
            board.position = observer.position + observer.rotation * seen->positionM;
        }
        if (seeing) {
            const SwarmBoardState &target = m_boards[seeing->targetId];
            if (seen)
                board.rotation = aligning(seeing->positionM.normalized(),
                                          (target.position - board.position).normalized(), m_config.upright);
            else
                board.position = target.position - board.rotation * seeing->positionM;
        }
        board.initialised = seen || seeing;
    }
}

std::vector<SwarmPose> SwarmEstimator::solve(double hostTimeS)
{
    forget(hostTimeS);
    std::vector<const SwarmObservation *> window;
    for (const auto &[pair, observations] : m_observations) {
        for (const SwarmObservation &o : observations) {
            if (o.hostTimeS <= hostTimeS)
                window.push_back(&o);
        }
    }
    const std::vector<std::uint16_t> linked = linkedToReference(window);
    initialise(window, linked);
    SwarmProblem problem(m_config, m_boards, window, linked);
    m_gatedInLastSolve = problem.minimise();
    return problem.poses(hostTimeS);
}

} // namespace reloki
