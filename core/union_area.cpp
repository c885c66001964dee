#include "core/union_area.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace droptort {
namespace {

struct Circle {
    double x, y, r;
};

// ∫ sqrt(r² - v²) dv from 0 to u. Written with one s = sqrt(r² - u²) in both terms (atan2,
// not asin(u / r)): an event height one ulp off a disc's top then costs O(ulp^1.5), not
// O(sqrt(ulp)), because the first-order errors of the two terms cancel.
double half_chord_integral(double u, double r) {
    u = std::clamp(u, -r, r);
    const double s = std::sqrt(std::max(0.0, (r - u) * (r + u)));
    return 0.5 * (u * s + r * r * std::atan2(u, s));
}

// An interval endpoint at height y: a box edge (constant) or one side of a circle.
struct Edge {
    int circle;   // -1: box edge at 'value'
    double sign;  // -1 left side of the circle, +1 right side
    double value; // position at the slab's mid height
};

// ∫_{ya}^{yb} position(edge) dy.
double integrate_edge(const Edge& e, const std::vector<Circle>& cs, double ya, double yb,
                      double box_value) {
    if (e.circle < 0) return box_value * (yb - ya);
    const Circle& c = cs[static_cast<std::size_t>(e.circle)];
    return c.x * (yb - ya) +
           e.sign * (half_chord_integral(yb - c.y, c.r) - half_chord_integral(ya - c.y, c.r));
}

}  // namespace

double union_area_in_box(const Medium& medium) {
    const double W = medium.domain.width, H = medium.domain.height;
    std::vector<Circle> cs;
    for (const Grain& g : medium.grains) {
        cs.push_back({g.x, g.y, g.r});
        if (medium.domain.periodic_x) {
            if (g.x - g.r < 0.0) cs.push_back({g.x + W, g.y, g.r});
            if (g.x + g.r > W) cs.push_back({g.x - W, g.y, g.r});
        }
    }
    // Every height at which the order of interval endpoints can change: circle tops and
    // bottoms, circle-circle intersections, circle crossings of x = 0 and x = W.
    std::vector<double> ys = {0.0, H};
    auto add = [&](double y) {
        if (y > 0.0 && y < H) ys.push_back(y);
    };
    for (const Circle& c : cs) {
        add(c.y - c.r);
        add(c.y + c.r);
        for (double edge : {0.0, W}) {
            const double dx = edge - c.x;
            if (std::abs(dx) < c.r) {
                const double h = std::sqrt(c.r * c.r - dx * dx);
                add(c.y - h);
                add(c.y + h);
            }
        }
    }
    std::vector<std::size_t> order(cs.size());
    for (std::size_t i = 0; i < cs.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cs[a].x < cs[b].x; });
    double rmax = 0.0;
    for (const Circle& c : cs) rmax = std::max(rmax, c.r);
    for (std::size_t ia = 0; ia < order.size(); ++ia) {
        const Circle& a = cs[order[ia]];
        for (std::size_t ib = ia + 1; ib < order.size(); ++ib) {
            const Circle& b = cs[order[ib]];
            if (b.x - a.x > a.r + rmax) break;
            const double dx = b.x - a.x, dy = b.y - a.y;
            const double d2 = dx * dx + dy * dy, d = std::sqrt(d2);
            if (d >= a.r + b.r || d <= std::abs(a.r - b.r) || d == 0.0) continue;
            const double l = (a.r * a.r - b.r * b.r + d2) / (2.0 * d);
            const double h = std::sqrt(std::max(0.0, a.r * a.r - l * l));
            const double my = a.y + l * dy / d;
            add(my + h * dx / d);
            add(my - h * dx / d);
        }
    }
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());

    struct Interval {
        Edge left, right;
    };
    std::vector<Interval> iv;
    double area = 0.0;
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
        const double ya = ys[k], yb = ys[k + 1];
        if (!(yb > ya)) continue;
        const double ym = 0.5 * (ya + yb);
        iv.clear();
        for (std::size_t i = 0; i < cs.size(); ++i) {
            const Circle& c = cs[i];
            const double u = ym - c.y;
            if (std::abs(u) >= c.r) continue;
            const double h = std::sqrt(c.r * c.r - u * u);
            const int ci = static_cast<int>(i);
            Edge l{ci, -1.0, c.x - h}, r{ci, +1.0, c.x + h};
            if (r.value <= 0.0 || l.value >= W) continue;
            if (l.value < 0.0) l = {-1, 0.0, 0.0};
            if (r.value > W) r = {-1, 0.0, W};
            iv.push_back({l, r});
        }
        std::sort(iv.begin(), iv.end(),
                  [](const Interval& a, const Interval& b) { return a.left.value < b.left.value; });
        std::size_t i = 0;
        while (i < iv.size()) {
            Edge left = iv[i].left, right = iv[i].right;
            std::size_t j = i + 1;
            while (j < iv.size() && iv[j].left.value <= right.value) {
                if (iv[j].right.value > right.value) right = iv[j].right;
                ++j;
            }
            area += integrate_edge(right, cs, ya, yb, right.value) -
                    integrate_edge(left, cs, ya, yb, left.value);
            i = j;
        }
    }
    return area;
}

double measured_porosity(const Medium& medium) {
    return 1.0 - union_area_in_box(medium) / (medium.domain.width * medium.domain.height);
}

}  // namespace droptort
