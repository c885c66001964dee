#include "experiments/output/render.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace droptort {

namespace {

// Strokes a centre-of-mass path wrapped into the periodic frame, broken where it crosses
// the seam (the droplet's own x is unwrapped).
void stroke_wrapped_path(cairo_t* cr, const std::vector<PathPoint>& path, double W, bool periodic) {
    if (path.empty()) return;
    auto wrap = [&](double x) { return periodic ? x - W * std::floor(x / W) : x; };
    double prev = wrap(path.front().x);
    cairo_move_to(cr, prev, path.front().y);
    for (const PathPoint& q : path) {
        const double x = wrap(q.x);
        if (std::abs(x - prev) > 0.5 * W) cairo_move_to(cr, x, q.y);
        else cairo_line_to(cr, x, q.y);
        prev = x;
    }
    cairo_stroke(cr);
}

}  // namespace

void render_png(const std::string& path, const Medium& m, const std::vector<DropletResult>& drops,
                double start_y, const RenderOptions& opt) {
    const double W = m.domain.width, H = m.domain.height;
    const double margin = 0.04 * W;
    const double s = opt.width_px / (W + 2 * margin);
    // The subtitle's lines ('\n' separates them), 16 px each above the usual top.
    std::vector<std::string> sub_lines;
    for (std::size_t from = 0; !opt.subtitle.empty() && from <= opt.subtitle.size();) {
        const std::size_t nl = std::min(opt.subtitle.find('\n', from), opt.subtitle.size());
        sub_lines.push_back(opt.subtitle.substr(from, nl - from));
        from = nl + 1;
    }
    double y_lo = -0.12 * H, y_hi = start_y + 0.06 * H + 16.0 * static_cast<double>(sub_lines.size()) / s;
    for (const DropletResult& d : drops)
        for (const PathPoint& q : d.path) y_lo = std::min(y_lo, q.y - 0.05 * H);
    for (const auto& path : opt.thin_paths)
        for (const PathPoint& q : path) y_lo = std::min(y_lo, q.y - 0.05 * H);
    const int w_px = opt.width_px;
    const int h_px = static_cast<int>(std::ceil((y_hi - y_lo) * s));
    cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w_px, h_px);
    cairo_t* cr = cairo_create(surf);
    // Simulation units to pixels, y up.
    cairo_translate(cr, margin * s, y_hi * s);
    cairo_scale(cr, s, -s);
    const double px = 1.0 / s;

    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.96, 0.97, 1.0);  // the medium's box
    cairo_rectangle(cr, 0, 0, W, H);
    cairo_fill(cr);

    const bool has_thick = opt.thick >= 0 && static_cast<std::size_t>(opt.thick) < drops.size();
    std::set<int> touched;
    for (std::size_t i = 0; i < drops.size(); ++i)
        if (!has_thick || i == static_cast<std::size_t>(opt.thick))
            touched.insert(drops[i].touched_grains.begin(), drops[i].touched_grains.end());
    cairo_save(cr);
    cairo_rectangle(cr, 0, -H, W, 3 * H);  // periodic images are cut at the box's sides
    cairo_clip(cr);
    for (std::size_t i = 0; i < m.grains.size(); ++i) {
        const Grain& g = m.grains[i];
        const bool hit = touched.count(static_cast<int>(i)) > 0;
        for (double shift : {-W, 0.0, W}) {
            if (shift != 0.0 && !m.domain.periodic_x) continue;
            cairo_new_sub_path(cr);
            cairo_arc(cr, g.x + shift, g.y, g.r, 0, 2 * std::numbers::pi);
            if (hit) cairo_set_source_rgb(cr, 0.45, 0.47, 0.52);
            else cairo_set_source_rgb(cr, 0.72, 0.74, 0.78);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0.3, 0.3, 0.35);
            cairo_set_line_width(cr, 0.8 * px);
            cairo_stroke(cr);
        }
    }
    cairo_restore(cr);
    // Medium boundaries: top and bottom interfaces dashed.
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.0 * px);
    const double dash[] = {4 * px, 3 * px};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, 0, H);
    cairo_line_to(cr, W, H);
    cairo_move_to(cr, 0, 0);
    cairo_line_to(cr, W, 0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);

    auto wrap = [&](double x) { return m.domain.periodic_x ? x - W * std::floor(x / W) : x; };
    auto draw_path = [&](const std::vector<PathPoint>& path) { stroke_wrapped_path(cr, path, W, m.domain.periodic_x); };
    for (const auto& path : opt.thin_paths) {
        if (path.empty()) continue;
        cairo_set_source_rgba(cr, 0.35, 0.35, 0.4, 0.45);
        cairo_set_line_width(cr, 0.8 * px);
        draw_path(path);
    }
    // The thick droplet last, on top of the thin ones.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < drops.size(); ++i)
        if (!has_thick || i != static_cast<std::size_t>(opt.thick)) order.push_back(i);
    if (has_thick) order.push_back(static_cast<std::size_t>(opt.thick));
    for (std::size_t i : order) {
        const DropletResult& d = drops[i];
        const bool single = has_thick ? i == static_cast<std::size_t>(opt.thick) : drops.size() == 1;
        if (d.path.empty()) continue;
        const double alpha = single ? 1.0 : has_thick ? 0.4 : 0.5;
        if (d.status == Status::exited) cairo_set_source_rgba(cr, 0.05, 0.25, 0.8, alpha);
        else cairo_set_source_rgba(cr, 0.8, 0.2, 0.1, alpha);
        cairo_set_line_width(cr, (single ? 2.5 : 1.0) * px);
        draw_path(d.path);
        if (!d.ring_x.empty() && (!has_thick || single)) {  // beside a thick droplet only its ring
            const double shift = wrap(d.path.back().x) - d.path.back().x;
            // Black: red is the colour of a stuck droplet's path.
            cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
            cairo_set_line_width(cr, 1.5 * px);
            for (std::size_t i = 0; i < d.ring_x.size(); ++i) {
                if (i == 0) cairo_move_to(cr, d.ring_x[i] + shift, d.ring_y[i]);
                else cairo_line_to(cr, d.ring_x[i] + shift, d.ring_y[i]);
            }
            cairo_close_path(cr);
            cairo_stroke(cr);
        }
    }
    // Start markers.
    for (const DropletResult& d : drops) {
        cairo_set_source_rgb(cr, 0.1, 0.6, 0.2);
        cairo_arc(cr, wrap(d.x0), start_y, 3 * px, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
    }
    if (!opt.title.empty()) {
        cairo_identity_matrix(cr);
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, 14);
        cairo_move_to(cr, 8, 18);
        cairo_show_text(cr, opt.title.c_str());
        cairo_set_font_size(cr, 12);
        for (std::size_t i = 0; i < sub_lines.size(); ++i) {
            cairo_move_to(cr, 8, 34 + 16 * static_cast<double>(i));
            cairo_show_text(cr, sub_lines[i].c_str());
        }
    }
    cairo_destroy(cr);
    const cairo_status_t st = cairo_surface_write_to_png(surf, path.c_str());
    cairo_surface_destroy(surf);
    if (st != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot write PNG '" + path + "': " + cairo_status_to_string(st));
}

void render_occupancy_png(const std::string& path, const Medium& m, const std::vector<DropletResult>& drops,
                          double start_y, const std::string& title) {
    const double W = m.domain.width, H = m.domain.height;
    const double margin = 0.04 * W;
    const int w_px = 700;
    const double s = w_px / (W + 2 * margin);
    const double y_lo = -0.12 * H, y_hi = start_y + 0.06 * H;
    const int h_px = static_cast<int>(std::ceil((y_hi - y_lo) * s));
    cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w_px, h_px);
    cairo_t* cr = cairo_create(surf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_translate(cr, margin * s, y_hi * s);
    cairo_scale(cr, s, -s);
    const double px = 1.0 / s;
    auto wrap = [&](double x) { return m.domain.periodic_x ? x - W * std::floor(x / W) : x; };
    // Exited droplets' paths in light grey, under everything.
    cairo_set_source_rgba(cr, 0.55, 0.55, 0.55, 0.6);
    cairo_set_line_width(cr, 0.8 * px);
    for (const DropletResult& d : drops)
        if (d.status == Status::exited) stroke_wrapped_path(cr, d.path, W, m.domain.periodic_x);
    // Occupancy: a faint dot per recorded centre position; time spent accumulates darkness.
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.03);
    for (const DropletResult& d : drops)
        for (const PathPoint& q : d.path) {
            cairo_new_sub_path(cr);
            cairo_arc(cr, wrap(q.x), q.y, 2.0 * px, 0, 2 * std::numbers::pi);
            cairo_fill(cr);
        }
    // Grains as wireframe, periodic images cut at the box's sides.
    cairo_save(cr);
    cairo_rectangle(cr, 0, -H, W, 3 * H);
    cairo_clip(cr);
    cairo_set_source_rgb(cr, 0.15, 0.2, 0.45);
    cairo_set_line_width(cr, 1.0 * px);
    for (const Grain& g : m.grains)
        for (double shift : {-W, 0.0, W}) {
            if (shift != 0.0 && !m.domain.periodic_x) continue;
            cairo_new_sub_path(cr);
            cairo_arc(cr, g.x + shift, g.y, g.r, 0, 2 * std::numbers::pi);
            cairo_stroke(cr);
        }
    cairo_restore(cr);
    cairo_identity_matrix(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 14);
    cairo_move_to(cr, 8, 18);
    cairo_show_text(cr, title.c_str());
    cairo_destroy(cr);
    const cairo_status_t st = cairo_surface_write_to_png(surf, path.c_str());
    cairo_surface_destroy(surf);
    if (st != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot write PNG '" + path + "': " + cairo_status_to_string(st));
}

}  // namespace droptort
