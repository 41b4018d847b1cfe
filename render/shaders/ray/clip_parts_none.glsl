// Fills hook `clip_parts` for scenes without fading or an exploded view: nothing (main
// integrates the clipped intervals itself).
