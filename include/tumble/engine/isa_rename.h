/* Force-included (-include) into each of the three compiles of the kernel files (isa.h), with
 * TB_ISA_SUFFIX set to _x86_64, _v3 or _v4: every exported function of those files gets the
 * path's suffix, in its definition, its prototype and its calls from the other kernel files, so
 * that the copies sit side by side in one binary and isa.c can call each. The list is isa.h's
 * TB_ISA_FUNCS (a name missing here is defined three times: the link fails). */
#ifndef TUMBLE_ENGINE_ISA_RENAME_H
#define TUMBLE_ENGINE_ISA_RENAME_H
#ifndef TB_ISA_SUFFIX
#error "isa_rename.h is for the kernels' per-path compiles (CMakeLists.txt sets TB_ISA_SUFFIX)"
#endif
#define TB_ISA_CAT2(a, b) a##b
#define TB_ISA_CAT(a, b) TB_ISA_CAT2(a, b)
#define TB_ISA_NAME(f) TB_ISA_CAT(f, TB_ISA_SUFFIX)
#define tb_pairs_tables TB_ISA_NAME(tb_pairs_tables)
#define tb_pairs_block TB_ISA_NAME(tb_pairs_block)
#define tb_nlist_init TB_ISA_NAME(tb_nlist_init)
#define tb_nlist_free TB_ISA_NAME(tb_nlist_free)
#define tb_nlist_build TB_ISA_NAME(tb_nlist_build)
#define tb_nlist_find TB_ISA_NAME(tb_nlist_find)
#define tb_nlist_top2_disp2 TB_ISA_NAME(tb_nlist_top2_disp2)
#define tb_nlist_bytes_per_grain TB_ISA_NAME(tb_nlist_bytes_per_grain)
#define tb_grains_alloc TB_ISA_NAME(tb_grains_alloc)
#define tb_grains_alloc_history TB_ISA_NAME(tb_grains_alloc_history)
#define tb_grains_free TB_ISA_NAME(tb_grains_free)
#define tb_grains_permute TB_ISA_NAME(tb_grains_permute)
#define tb_grains_mirror TB_ISA_NAME(tb_grains_mirror)
#define tb_grains_copy TB_ISA_NAME(tb_grains_copy)
#define tb_grains_bytes_per_grain TB_ISA_NAME(tb_grains_bytes_per_grain)
#define tb_walls_grain TB_ISA_NAME(tb_walls_grain)
#define tb_walls_grains TB_ISA_NAME(tb_walls_grains)
#define tb_walls_zero_range TB_ISA_NAME(tb_walls_zero_range)
#define tb_sweep_range TB_ISA_NAME(tb_sweep_range)
/* the AVX2 path's permutation tables (neighbor.c, used by pairs.c too): in the v3 copy only */
#define tb_avx2_tables TB_ISA_NAME(tb_avx2_tables)
#define tb_avx2_left_pd TB_ISA_NAME(tb_avx2_left_pd)
#define tb_avx2_left_pi TB_ISA_NAME(tb_avx2_left_pi)
#endif
