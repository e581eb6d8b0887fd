// Plausible colours for the parts of procedural objects, drawn per object so that
// a training set shows a spread of materials. All colours are linear RGB.
#pragma once

#include "trainer/data/rng.h"
#include "trainer/data/synth/parts.h"

namespace ptn::data {

// Converts an sRGB colour (0..1, as a designer picks it) to linear RGB.
Color srgb(float r, float g, float b);
// The colour scaled by `factor` (darker below 1), clamped to [0, 1].
Color tint(const Color& c, float factor);

// Material families; each draws a base colour and jitters its brightness a little.
Color wood(Rng& rng);       // birch to walnut
Color metal(Rng& rng);      // chrome, steel, brass, black metal
Color fabric(Rng& rng);     // muted upholstery colours
Color leather(Rng& rng);    // black, brown, tan, cream
Color plastic(Rng& rng);    // white, greys, black and a few bright colours
Color paint(Rng& rng);      // car and boat paint
Color dark_grey(Rng& rng);  // tyres, rubber, electronics
Color pale(Rng& rng);       // linen, plaster, mattresses, sails
Color bright(Rng& rng);     // book spines, containers, accents
Color glass();              // tinted windows
Color screen();             // a switched-off display

}  // namespace ptn::data
