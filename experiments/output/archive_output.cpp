#include "experiments/output/archive_output.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/output/render.hpp"
#include "objectives/search_space.hpp"

namespace droptort {

namespace fs = std::filesystem;

void write_archive(const fs::path& out, const nlohmann::json& archive, const Medium& start, const SimParams& params,
                   const std::function<std::vector<double>(const std::vector<double>&)>& full_layout) {
    nlohmann::json elites = nlohmann::json::array();
    std::vector<Medium> media;
    std::vector<DropletResult> singles;
    std::size_t best = 0;
    double best_value = -INFINITY;
    SimOptions so;
    so.record_path = true;
    const double mid[] = {0.5 * start.domain.width};
    for (const nlohmann::json& e : archive.at("elites")) {
        Medium m = with_layout(start, full_layout(e.at("layout").get<std::vector<double>>()));
        m.porosity = measured_porosity(m);
        m.generator.kind = "search";
        DropletResult d = simulate_droplets(m, params, mid, so).front();
        nlohmann::json j = e;
        j.erase("layout");
        j["medium"] = medium_to_json(m);
        j["tortuosity"] = d.tortuosity;
        j["single_status"] = to_string(d.status);
        if (e.at("value").get<double>() > best_value) {
            best_value = e.at("value").get<double>();
            best = elites.size();
        }
        elites.push_back(std::move(j));
        media.push_back(std::move(m));
        singles.push_back(std::move(d));
    }
    PendingFile file(out / "archive.json");
    file.write(nlohmann::json{{"schema", kArchiveSchema}, {"axes", archive.at("axes")}, {"best", best}, {"elites", elites}}
                   .dump(1) +
               "\n");

    // The grid: every elite drawn by render_png into a temporary tile, the tiles scaled in.
    const int cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(media.size())))));
    const int rows = std::max(1, (static_cast<int>(media.size()) + cols - 1) / cols);
    const int tile = 220;
    cairo_surface_t* grid = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, cols * tile, rows * tile);
    cairo_t* cr = cairo_create(grid);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    for (std::size_t i = 0; i < media.size(); ++i) {
        const fs::path tmp = out / ("archive.tile.tmp." + std::to_string(i) + ".png");
        RenderOptions ro;
        ro.width_px = 400;
        char title[96];
        std::snprintf(title, sizeof title, "value %.3f, %g grains", elites[i].at("value").get<double>(),
                      elites[i].at("touched").get<double>());
        ro.title = title;
        render_png(tmp.string(), media[i], {singles[i]}, start_height(media[i], params), ro);
        cairo_surface_t* t = cairo_image_surface_create_from_png(tmp.c_str());
        fs::remove(tmp);
        if (cairo_surface_status(t) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(t);
            continue;
        }
        const double w = cairo_image_surface_get_width(t), h = cairo_image_surface_get_height(t);
        const double scale = std::min((tile - 6) / w, (tile - 6) / h);
        const double x0 = static_cast<double>(i % cols) * tile, y0 = static_cast<double>(i / cols) * tile;
        cairo_save(cr);
        cairo_translate(cr, x0 + 3, y0 + 3);
        cairo_scale(cr, scale, scale);
        cairo_set_source_surface(cr, t, 0, 0);
        cairo_paint(cr);
        cairo_restore(cr);
        cairo_surface_destroy(t);
        if (i == best) {
            cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
            cairo_set_line_width(cr, 3);
            cairo_rectangle(cr, x0 + 1.5, y0 + 1.5, tile - 3, tile - 3);
            cairo_stroke(cr);
        }
    }
    cairo_destroy(cr);
    PendingFile png(out / "archive.png");
    const cairo_status_t st = cairo_surface_write_to_png(grid, png.temp_path().c_str());
    cairo_surface_destroy(grid);
    if (st != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot write PNG '" + png.temp_path().string() + "': " + cairo_status_to_string(st));
    file.commit();
    png.commit();
}

}  // namespace droptort
