#include <algorithm>
#include <cmath>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "products.hpp"

namespace granfd {

namespace {

// One file's drag segments: χ_s(τ) of each segment inside the window (fresh signs each), per
// species, with the tagged particles per species and the unwrapping's warnings.
struct FileDrag {
  std::vector<std::vector<std::vector<double>>> chi;  // [segment][s][m]
  std::vector<std::size_t> tagged_per_species;
  std::vector<std::string> warnings;
};

FileDrag drag_segments_of(Ensemble& ens, std::size_t k) {
  const std::size_t S = ens.n_species();
  const auto d = static_cast<std::size_t>(ens.dimension());
  const auto spacing = ens.frame_spacing();
  const auto& options = ens.options();
  auto& reader = ens.reader(k);
  const auto& info = reader.info();
  if (!info.markers.has_drag || info.markers.drag.segments.empty())
    throw InputError(info.path.string() +
                     ": the mobility needs drag markers (/parameters/granfd/perturbation/drag), which the file lacks");
  const auto& drag = info.markers.drag;
  double xi = 0;
  for (double f : drag.force) xi += f * f;
  xi = std::sqrt(xi);
  std::vector<double> direction(d);
  for (std::size_t a = 0; a < d; ++a) direction[a] = drag.force[a] / xi;
  const std::vector<std::size_t> tagged_per_species = drag.tagged_per_species(info.species, S);
  const auto [a, b] = ens.frames(k);
  // Each segment: origin = first frame at or after its switch-on, end = last frame before it
  // is switched off (or the end of the window).
  struct Active {
    std::size_t origin, end;
    std::vector<double> x0;                // projected unwrapped position of each tagged particle at the origin
    std::vector<std::vector<double>> chi;  // [s][m]
    const DragSegment* segment;
  };
  std::vector<Active> segments;
  for (const auto& seg : drag.segments) {
    const auto origin =
        static_cast<std::size_t>(std::lower_bound(info.step.begin(), info.step.end(), seg.step_on) - info.step.begin());
    std::size_t end = b;
    if (seg.step_off >= 0)
      end = std::min(end, static_cast<std::size_t>(std::upper_bound(info.step.begin(), info.step.end(), seg.step_off) -
                                                   info.step.begin()));
    if (origin < a || origin + 1 >= end) continue;
    std::size_t lags = end - origin;
    if (options.max_lag)
      lags = std::min(lags, static_cast<std::size_t>(std::floor(*options.max_lag / *spacing + 1e-9)) + 1);
    segments.push_back(
        {origin, origin + lags, {}, std::vector<std::vector<double>>(S, std::vector<double>(lags, 0.0)), &seg});
  }
  Unwrapper unwrapper(info, options.unwrap);
  FrameBlock block;
  const std::size_t chunk = reader.preferred_block_frames();
  const std::size_t stop =
      segments.empty()
          ? 0
          : std::max_element(segments.begin(), segments.end(), [](auto& x, auto& y) { return x.end < y.end; })->end;
  const std::size_t begin =
      unwrapper.mode() == UnwrapMode::minimum_image ? 0 : (segments.empty() ? 0 : segments.front().origin);
  for (std::size_t first = begin; first < stop; first += chunk) {
    const std::size_t count = std::min(chunk, stop - first);
    block = reader.read(first, count, unwrapper.required_fields(), std::move(block));
    const auto x = unwrapper.unwrap(block);
    for (std::size_t t = 0; t < count; ++t) {
      const std::size_t frame = first + t;
      const double* xf = x.data() + t * block.frame_stride();
      for (auto& seg : segments) {
        if (frame < seg.origin || frame >= seg.end) continue;
        if (frame == seg.origin) {
          seg.x0.resize(drag.tagged.size());
          for (std::size_t j = 0; j < drag.tagged.size(); ++j) {
            double p = 0;
            for (std::size_t ax = 0; ax < d; ++ax)
              p += direction[ax] * xf[static_cast<std::size_t>(drag.tagged[j]) * d + ax];
            seg.x0[j] = p;
          }
        }
        const std::size_t m = frame - seg.origin;
        for (std::size_t j = 0; j < drag.tagged.size(); ++j) {
          const auto i = static_cast<std::size_t>(drag.tagged[j]);
          double p = 0;
          for (std::size_t ax = 0; ax < d; ++ax) p += direction[ax] * xf[i * d + ax];
          const auto s = static_cast<std::size_t>(info.species[i]);
          seg.chi[s][m] += seg.segment->sign[j] * (p - seg.x0[j]) / (xi * static_cast<double>(tagged_per_species[s]));
        }
      }
    }
  }
  FileDrag out;
  out.tagged_per_species = tagged_per_species;
  out.warnings = unwrapper.warnings();
  for (auto& seg : segments) out.chi.push_back(std::move(seg.chi));
  return out;
}

void put_drag(Ensemble& ens, std::size_t k, const FileDrag& f) {
  Archive& a = ens.products();
  const std::string key = Ensemble::product_key(k, "drag");
  detail::put_curve_sets(a, key + "/segments", f.chi);
  a.numbers[key + "/tagged_per_species"] = {f.tagged_per_species.begin(), f.tagged_per_species.end()};
  detail::put_lines(a, key + "/warnings", f.warnings);
}

FileDrag get_drag(const Ensemble& ens, std::size_t k) {
  const Archive& a = ens.products();
  const std::string where = ens.product_source(k), key = Ensemble::product_key(k, "drag");
  FileDrag f;
  f.chi = detail::get_curve_sets(a, key + "/segments", where);
  for (double x : a.number_array(key + "/tagged_per_species", where))
    f.tagged_per_species.push_back(static_cast<std::size_t>(x));
  f.warnings = detail::get_lines(a, key + "/warnings", where);
  if (f.tagged_per_species.size() != ens.n_species()) throw FormatError(where + ": " + key + " is for other species");
  for (const auto& segment : f.chi) {
    bool fits = segment.size() == ens.n_species() && !segment[0].empty();
    for (const auto& curve : segment) fits = fits && curve.size() == segment[0].size();
    if (!fits)
      throw FormatError(where + ": " + key + " has a segment that is not one curve per species, of one length");
  }
  return f;
}

}  // namespace

MobilityResult compute_mobility(Ensemble& ens) {
  ens.require(Field::position, "the mobility");
  const std::size_t S = ens.n_species();
  const auto spacing = ens.frame_spacing();
  if (!spacing)
    throw InputError(ens.info(0).path.string() + ": frame times are not uniform; χ(τ) needs uniform sampling");
  const auto& options = ens.options();
  std::vector<CurveSamples> per_species(S);
  CurveSamples global;
  MobilityResult r;
  std::vector<std::string> unwrap_warnings;
  for (std::size_t k = 0; k < ens.size(); ++k) {
    const FileDrag f = detail::per_file(
        ens, k, "drag", [&] { return drag_segments_of(ens, k); }, [&](const FileDrag& d) { put_drag(ens, k, d); },
        [&] { return get_drag(ens, k); });
    for (const auto& w : f.warnings) unwrap_warnings.push_back(w);
    for (const auto& chi : f.chi) {
      std::vector<double> g(chi[0].size(), 0.0), w(chi[0].size(), 1.0);
      for (std::size_t s = 0; s < S; ++s) {
        if (f.tagged_per_species[s] == 0) continue;
        per_species[s].add(chi[s], w);
        for (std::size_t m = 0; m < g.size(); ++m) g[m] += ens.fraction(s) * chi[s][m];
      }
      global.add(g, w);
      ++r.segments;
    }
  }
  if (r.segments == 0) throw InputError(ens.info(0).path.string() + ": no drag segment lies inside the window");
  for (std::size_t s = 0; s < S; ++s) r.chi.push_back(per_species[s].result(*spacing));
  r.global_chi = global.result(*spacing);
  const double no_limit = INFINITY;  // segments are independent at every lag
  auto mobility = [&](const CurveSamples& samples, const std::string& name, LinearFitWindow& fit) {
    fit = linear_fit_window(samples, *spacing, options.fit_begin, options.fit_end, no_limit, "χ_" + name + "(τ)");
    return fitted_slope(samples, *spacing, fit, 1.0);
  };
  bool every_species_tagged = true;
  r.fits.resize(S);
  for (std::size_t s = 0; s < S; ++s) {
    r.mobility.push_back(per_species[s].samples() ? mobility(per_species[s], ens.species_name(s), r.fits[s])
                                                  : Estimate{std::nan(""), std::nan(""), 0, "no tagged particle"});
    every_species_tagged = every_species_tagged && per_species[s].samples() > 0;
  }
  // χ = Σ x_s χ_s needs every species dragged; otherwise there is no global mobility.
  r.global_mobility = every_species_tagged ? mobility(global, "global", r.global_fit)
                                           : Estimate{std::nan(""), std::nan(""), 0, "not every species is dragged"};
  if (!every_species_tagged) r.global_chi = Curve{};
  for (const auto& w : unwrap_warnings) {
    for (auto& mu : r.mobility) add_warning(mu, w);
    add_warning(r.global_mobility, w);
  }
  r.method = "over " + std::to_string(r.segments) + " drag segments (fresh signs each)";
  return r;
}

}  // namespace granfd
