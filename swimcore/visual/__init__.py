"""Pictures that move: animations of the swimmer in the lab frame (animation.py) and the
self-contained explorer page of an atlas (explorer.py, page.py), on the chain's geometry
(geometry.py).  Uses maps and everything below; imports no plotting library until a
function that draws is called."""
