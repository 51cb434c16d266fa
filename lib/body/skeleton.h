/* skeleton.h - the canonical body, and how a BVH skeleton maps onto it.
 *
 * The canonical body is 16 joints in a fixed order (CANON_*), the same for
 * every skeleton, and 15 bones between them for drawing.  "l" is the
 * actor's left.  lshoulder is the shoulder joint at the top of the upper
 * arm (not the clavicle), lhip the hip joint at the top of the thigh, chest
 * the top of the spine where the arms and the neck branch.
 *
 * A skeleton is mapped by structure first and by names only where
 * structure cannot tell (skel_map_rules):
 *   - head, wrists and ankles are found by name: after lower-casing, taking
 *     the part after the last ':' (mixamorig:), dropping the separators
 *     ' ', '_', '-', '.' and a leading "bip01", "bip001" or "joint", a name
 *     must be exactly HEAD, or SIDE+WORD / WORD+SIDE with SIDE one of
 *     "left", "l" ("right", "r") and WORD "wrist" then "hand" (wrist) or
 *     "ankle" then "foot" (ankle): the first word of the list that some
 *     joint has wins, and the first such joint in file order;
 *   - the elbow is the wrist's parent, the shoulder the elbow's, the knee
 *     the ankle's, the hip the knee's, the neck the head's, where "parent"
 *     skips links of zero length (a joint at its parent's place) and joints
 *     named with "twist" or "roll" (mid-bone helper joints);
 *   - chest is the nearest common ancestor of the two shoulders and the
 *     neck, hips that of the two hip joints and the chest (of the two hip
 *     joints alone when there is no chest).
 * So CMU's LeftShoulder (a clavicle, the parent of LeftArm) is never the
 * shoulder, while mocapbank's LeftShoulder (the parent of LeftElbow) is.
 * A --map file (skel_map_read) fixes any joints first; the rules derive the
 * rest from them.
 */
#ifndef MOCAPIDX_SKELETON_H
#define MOCAPIDX_SKELETON_H

#include <stddef.h>
#include "bvh.h"
#include "diag.h"
#include "io.h"

enum canon_joint {
    CANON_HIPS, CANON_CHEST, CANON_NECK, CANON_HEAD,
    CANON_LSHOULDER, CANON_LELBOW, CANON_LWRIST,
    CANON_RSHOULDER, CANON_RELBOW, CANON_RWRIST,
    CANON_LHIP, CANON_LKNEE, CANON_LANKLE,
    CANON_RHIP, CANON_RKNEE, CANON_RANKLE,
    CANON_JOINTS                /* 16 */
};

#define CANON_BONES 15

/* The canonical joint names ("hips", "chest", ... "rankle"), by index. */
extern const char *const canon_names[CANON_JOINTS];

/* The bones, as pairs of canonical joint indexes (parent first):
 * hips-chest chest-neck neck-head chest-lshoulder lshoulder-lelbow
 * lelbow-lwrist chest-rshoulder rshoulder-relbow relbow-rwrist hips-lhip
 * lhip-lknee lknee-lankle hips-rhip rhip-rknee rknee-rankle. */
extern const unsigned char canon_bones[CANON_BONES][2];

/* The index of a canonical joint name (exact, lower case), or -1. */
int canon_index(const char *name);

/* A mapping: map[c] is the joint index in bvh.joints of canonical joint c,
 * or -1 while unknown. */
typedef long skel_map[CANON_JOINTS];

/* Set every entry of map to -1. */
void skel_map_clear(skel_map map);

/* Read a --map file: lines "CANONICAL<TAB>JOINT" (blank lines and lines
 * starting with '#' ignored; a CRLF ending accepted) into map, entries
 * given override what map held.  An unknown canonical name, a joint name
 * the skeleton b lacks, a canonical name given twice or a line without a
 * TAB is an error with its line number. */
int skel_map_read(struct input *in, const struct bvh *b, skel_map map,
                  struct diag *d);

/* Fill the entries of map still -1 by the rules above (entries already set,
 * e.g. by skel_map_read, are kept and used to derive the others).  Returns
 * 0 when all 16 are known; otherwise -1, with bit c of *missing set for
 * every canonical joint not found (missing may be NULL) and d telling the
 * missing names (the caller may write a longer message from *missing, see
 * skel_missing_message). */
int skel_map_rules(const struct bvh *b, skel_map map, unsigned *missing,
                   struct diag *d);

/* The whole one-line message for a failed mapping: the missing canonical
 * joints, the skeleton's joint names (quoted, escaped) and the hint to use
 * --map.  Returns an allocated string (free it), or NULL when out of
 * memory. */
char *skel_missing_message(const struct bvh *b, unsigned missing);

#endif
