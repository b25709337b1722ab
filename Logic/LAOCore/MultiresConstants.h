// Constants shared by C++ (lao::multires, lao::Shading, Logic/LAOGL) and GLSL (#include'd into shaders): keep
// to #defines and comments so both languages read this file unchanged.
#ifndef LAO_MULTIRES_CONSTANTS_H
#define LAO_MULTIRES_CONSTANTS_H

// Edge of a block in voxels (Sec. 4.1: flat blocking with 16^3 blocks).
#define LAO_BLOCK_SIZE 16
// Levels per block: level L keeps (LAO_BLOCK_SIZE >> L)^3 samples: 16, 8, 4, 2, 1.
#define LAO_LEVEL_COUNT 5
// Coarsest level a non-empty block may get (4^3): the reverse index works at this granularity.
#define LAO_COARSEST_NONEMPTY_LEVEL 2
// Edge of a reverse-index cell in atlas texels (= the sample count of LAO_COARSEST_NONEMPTY_LEVEL).
#define LAO_CELL_SIZE 4
// Forward-index level value of an empty block that is not in the atlas; its value is the block's constant.
#define LAO_EMPTY_LEVEL 15
// Added to the level of an empty block that is in the atlas (at the separate empty-block LOD): the LAO pass
// computes it, the renderer skips it.
#define LAO_EMPTY_FLAG 16
// Reverse-index marker of an atlas cell that no block uses.
#define LAO_UNUSED_CELL 65535

// Work-group size of the LAO compute passes (x, y, z invocations).
#define LAO_LAO_GROUP_X 8
#define LAO_LAO_GROUP_Y 8
#define LAO_LAO_GROUP_Z 1
// Which invocations an LAO compute dispatch runs (uniform `tileMode`): the whole grid, or the work-group
// tiles of a region update listed in a buffer (dispatched LAO_MAX_TILES_PER_ROW a row), lit or reset to
// light 1.
#define LAO_TILES_ALL 0
#define LAO_TILES_LISTED 1
#define LAO_TILES_RESET 2
#define LAO_MAX_TILES_PER_ROW 65535
// Work-group size of the ray-casting pass (x, y invocations: pixels).
#define LAO_RENDER_GROUP_X 8
#define LAO_RENDER_GROUP_Y 8
// Dispatch modes of the packed LAO pass (uniform `mode`): one invocation per atlas texel, or per block (the
// blocks that are not in the atlas, lit at their centre).
#define LAO_PACKED_MODE_ATLAS 0
#define LAO_PACKED_MODE_BLOCKS 1
// Shading of the ray-casting pass (uniform `shading`): lao::Shading's values (Renderer.h).
#define LAO_SHADING_NONE 0
#define LAO_SHADING_LAO 1
#define LAO_SHADING_PHONG 2
#define LAO_SHADING_LAO_PHONG 3
// Most clip planes a pass takes (uniform array size).
#define LAO_MAX_CLIP_PLANES 8
// An atlas deeper than the largest 3D texture is split along z into up to this many textures (slot
// boundaries, so a block's samples lie in one); the shaders choose the texture per texel
// (packed_field.glsl, LAO_ATLAS_PARTS).
#define LAO_MAX_ATLAS_PARTS 4
// Most ray directions one packed LAO dispatch sums before it stores into the half-float light atlas: each
// store is off by up to one half-float ulp (2^-11 relative), so fewer stores keep the result within 1e-3
// of the CPU's.
#define LAO_MAX_DIRECTIONS_PER_DISPATCH 32

#endif
