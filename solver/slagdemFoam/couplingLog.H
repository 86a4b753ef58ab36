// The coupled run's record and progress: every coupling interval a row of coupling.csv in the case
// folder (the momentum the particles and the gas received, at full precision; the solid volume,
// min alpha, the DEM's kinetic energy and wall impacts) and, at most every few seconds (and at the
// first and last interval), one short progress line in the log: DEM step of all, share done,
// simulated time, the balance, elapsed and time left. Written by the master process.
#ifndef slagdem_couplingLog_H
#define slagdem_couplingLog_H

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace Foam
{
namespace slagdem
{

class CouplingLog
{
public:
    struct Row
    {
        std::int64_t step = 0;
        double time = 0;
        double P[3] = {0, 0, 0};   // momentum the particles received [kg m/s]
        bool twoWay = true;
        double G[3] = {0, 0, 0};   // momentum the gas received [kg m/s] (two-way)
        double solidVolume = 0, particleVolume = 0, minAlpha = 1;
        double kineticEnergy = 0;
        std::int64_t wallImpacts = 0;
    };

    static constexpr const char* header =
        "step,time,particles_px,particles_py,particles_pz,gas_px,gas_py,gas_pz,balance,"
        "solid_volume,particle_volume,min_alpha,dem_kinetic_energy,wall_impacts";

    // path: CASE/coupling.csv. A continued run keeps the rows up to its start step and goes on.
    CouplingLog(const std::string& path, std::int64_t startStep, std::int64_t endStep, bool master)
    :
        master_(master), startStep_(startStep), endStep_(endStep),
        t0_(std::chrono::steady_clock::now()), lastPrint_(t0_)
    {
        if (!master_) return;
        std::vector<std::string> kept;
        if (startStep > 0)
        {
            std::ifstream in(path);
            std::string line;
            bool first = true;
            while (std::getline(in, line))
            {
                if (first) { first = false; if (line == header) continue; break; }
                // rows up to the start step are kept (a row cut short by a kill, or not a row, is not)
                const std::size_t comma = line.find(',');
                if (comma == std::string::npos || comma == 0) continue;
                char* end = nullptr;
                const long long step = std::strtoll(line.c_str(), &end, 10);
                if (end == line.c_str() + comma && step <= startStep
                    && std::count(line.begin(), line.end(), ',') == std::count(header, header + std::strlen(header), ','))
                    kept.push_back(line);
            }
        }
        out_.open(path, std::ios::trunc);
        out_ << header << '\n';
        for (const std::string& l : kept) out_ << l << '\n';
        out_.flush();
    }

    // The row of one interval; returns the progress line when one is due (else "").
    std::string interval(const Row& r)
    {
        if (!master_) return std::string();
        const double balance = relBalance(r);
        const auto num = [](double x)
        {
            std::ostringstream o;
            o << std::setprecision(17) << x;
            return o.str();
        };
        std::vector<std::string> f = {std::to_string(r.step), num(r.time), num(r.P[0]), num(r.P[1]), num(r.P[2])};
        for (const double g : r.G) f.push_back(r.twoWay ? num(g) : std::string());  // (one-way: no gas side)
        f.push_back(r.twoWay ? num(balance) : std::string());
        f.push_back(r.twoWay ? num(r.solidVolume) : std::string());
        f.push_back(num(r.particleVolume));
        f.push_back(r.twoWay ? num(r.minAlpha) : std::string());
        f.push_back(num(r.kineticEnergy));
        f.push_back(std::to_string(r.wallImpacts));
        std::string row;
        for (std::size_t k = 0; k < f.size(); ++k) row += (k ? "," : "") + f[k];
        row += '\n';
        out_ << row;
        out_.flush();

        const auto now = std::chrono::steady_clock::now();
        const double elapsed = seconds(t0_, now);
        recent_.emplace_back(elapsed, r.step);
        while (recent_.size() > 2 && recent_.back().first - recent_.front().first > 60.0) recent_.pop_front();
        const bool last = r.step >= endStep_;
        if (!(first_ || last || seconds(lastPrint_, now) >= 5.0)) return std::string();
        first_ = false;
        lastPrint_ = now;
        std::ostringstream l;
        l << std::setprecision(3) << "Coupling: DEM step " << r.step << " of " << endStep_ << " ("
          << std::fixed << std::setprecision(1) << 100.0*done(r.step) << " %), t = " << std::defaultfloat
          << std::setprecision(4) << r.time << " s";
        if (r.twoWay)
            l << std::setprecision(2) << ", |P + G|/|G| " << balance << ", min alpha " << std::setprecision(3)
              << r.minAlpha;
        l << std::setprecision(3) << ", K " << r.kineticEnergy << " J, impacts " << r.wallImpacts << "; "
          << clock(elapsed) << " elapsed, " << (last ? std::string("done") : clock(left(r.step, elapsed)) + " left");
        return l.str();
    }

private:
    static double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
    {
        return std::chrono::duration<double>(b - a).count();
    }
    static double relBalance(const Row& r)
    {
        const double g = std::sqrt(r.G[0]*r.G[0] + r.G[1]*r.G[1] + r.G[2]*r.G[2]);
        const double s[3] = {r.P[0] + r.G[0], r.P[1] + r.G[1], r.P[2] + r.G[2]};
        return g > 0 ? std::sqrt(s[0]*s[0] + s[1]*s[1] + s[2]*s[2])/g : 0.0;
    }
    double done(std::int64_t step) const
    {
        return endStep_ > 0 ? double(step)/double(endStep_) : 1.0;
    }
    // from the slower of the whole run's rate and the last minute's: not optimistic when a growing
    // wall layer slows the DEM down
    double left(std::int64_t step, double elapsed) const
    {
        const double all = elapsed > 0 ? double(step - startStep_)/elapsed : 0.0;
        double rate = all;
        if (recent_.size() >= 2)
        {
            const double dt = recent_.back().first - recent_.front().first;
            const double ds = double(recent_.back().second - recent_.front().second);
            if (dt > 0 && ds > 0) rate = std::min(rate, ds/dt);
        }
        return rate > 0 ? double(endStep_ - step)/rate : 0.0;
    }
    static std::string clock(double s)
    {
        std::ostringstream o;
        if (s < 60) o << std::fixed << std::setprecision(1) << s << " s";
        else if (s < 3600) o << int(s/60) << " min " << int(std::fmod(s, 60.0)) << " s";
        else o << int(s/3600) << " h " << int(std::fmod(s, 3600.0)/60) << " min";
        return o.str();
    }

    bool master_;
    std::int64_t startStep_, endStep_;
    std::chrono::steady_clock::time_point t0_, lastPrint_;
    std::deque<std::pair<double, std::int64_t>> recent_;
    bool first_ = true;
    std::ofstream out_;
};

} // End namespace slagdem
} // End namespace Foam

#endif
