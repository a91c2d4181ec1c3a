// include/vcm/render/color_map.h — the colours of vcm's pictures: viridis for scalar fields,
// a fixed palette of 20 distinguishable colours for labels, and the feature colours.
//
// In: a value in [0, 1] (viridis) or an integer label. Out: an sRGB colour.
#pragma once

#include "vcm/render/image.h"

#include <cstdint>

namespace vcm {

/// Viridis, the perceptually uniform colour map of van der Walt and Smith (matplotlib 2.0, 2015,
/// CC0): dark blue (68, 1, 84) at 0 through green to yellow (253, 231, 37) at 1, lightness
/// increasing all along, readable in grey and by the colour-blind. Here: 33 samples, at
/// t = k/32, interpolated linearly (within 3/255 of the 256-entry definition). `t` is clamped
/// to [0, 1]; NaN gives the colour of 0.
[[nodiscard]] Rgb viridis(double t);

/// The number of colours in the categorical palette.
inline constexpr int kCategoricalColorCount = 20;

/// 20 colours picked by Glasbey's method (C. Glasbey, G. van der Heijden, V. Toh, A. Gray,
/// "Colour displays for categorical images", Color Research & Application 32(4), 2007): from a
/// strong blue on, each is the sRGB colour (grid step 15, CIE lightness 45-85, chroma 30-75)
/// farthest in CIELAB from those before it and from white, light grey and mid grey (background,
/// unflagged and missing points); any two differ by ΔE*ab >= 31. Label k gets colour k mod 20
/// (a negative k: k mod 20 made non-negative), so the first labels differ most.
[[nodiscard]] Rgb categorical_color(std::int64_t label);

/// The colours that `--color edge|corner|features` draws with.
inline constexpr Rgb kEdgeColor{215, 35, 35};       //!< red
inline constexpr Rgb kCornerColor{30, 80, 230};     //!< blue
inline constexpr Rgb kOtherPointColor{200, 200, 200};  //!< light grey: neither edge nor corner
inline constexpr Rgb kUniformColor{175, 190, 210};  //!< a light blue-grey: no field chosen
inline constexpr Rgb kMissingValueColor{120, 120, 120};  //!< NaN in a scalar field or label

}  // namespace vcm
