/* The body of the general laws' vector loop (engine/pairs.c: general_avx512, general_avx2), written
 * once over the vector width: the loads and stores around the law's own body, contact/law.inc,
 * which the scalar composition (contact/parts.h) includes too (tests/test_contact_parts.c,
 * tests/test_golden.c). The includer defines, for its width: VD (a vector of doubles), VM (a
 * mask), zero, one, sign, vdt and the coefficient tables L_k, L_kh, ... (one per entry of
 * contact/parts.h's TB_LAW_COEF_FIELDS); in the loop, live, q, vi, vj and the lane tables; and the
 * operations LD (masked load at q), GI / GJ (the first grains' / the partners' values), TB (the
 * lane's coefficient), MUL ADD SUB DIV SQRT MAX MIN NEG, GT NEQ MAND (masks), BLEND(k, a, b)
 * (k ? b : a), MASKZ_DIV(k, a, b) (k ? a / b : 0), STORE, MSTORE (masked), LOAD_PQ, RATIO; and
 * HERTZ, SPRING, ROLL (constants of the inlined copy); pairs.c defines them once per width. The
 * rolling part's body is contact/rolling.inc, the scalar part's own. Not a header: included
 * inside the loop. */
    const VD ri = LD(c->kri), rj = LD(c->krj), rs = ADD(ri, rj);
    const VD dist = BLEND(live, one, SQRT(LD(c->kr2)));
    const VD inv = DIV(one, dist), delta = SUB(rs, dist);
    const VD nx = MUL(LD(c->kdx), inv), ny = MUL(LD(c->kdy), inv), nz = MUL(LD(c->kdz), inv);
    VD jpx, jpy, jpz, jqx, jqy, jqz; /* the partners' predicted velocities and spins */
    LOAD_PQ(g->pq, vj, &jpx, &jpy, &jpz, &jqx, &jqy, &jqz);
    const VD vrx = SUB(GI(px), jpx), vry = SUB(GI(py), jpy), vrz = SUB(GI(pz), jpz);
    const VD cwx = ADD(MUL(ri, GI(qx)), MUL(rj, jqx)),
                  cwy = ADD(MUL(ri, GI(qy)), MUL(rj, jqy)),
                  cwz = ADD(MUL(ri, GI(qz)), MUL(rj, jqz));
    /* the law (contact/law.inc, the scalar composition's own body) */
    const VD CK = TB(L_k), CKH = TB(L_kh), CGN = TB(L_gamma_n), CCH = TB(L_ch), CMU = TB(L_mu);
    const VD CGT = TB(L_g_t), CKT = TB(L_kt), CKTH = TB(L_kth), CGTS = TB(L_gts), CGTH = TB(L_gth);
#define LAW_SPRING_INPUTS                                                                          \
  const VD hx = LD(c->hx), hy = LD(c->hy), hz = LD(c->hz);                                         \
  const VD urx = SUB(GI(vx), GJ(vx)), ury = SUB(GI(vy), GJ(vy)), urz = SUB(GI(vz), GJ(vz));        \
  const VD uwx = ADD(MUL(ri, GI(wx)), MUL(rj, GJ(wx))), uwy = ADD(MUL(ri, GI(wy)), MUL(rj, GJ(wy))), \
           uwz = ADD(MUL(ri, GI(wz)), MUL(rj, GJ(wz)));
#include "tumble/contact/law.inc"
#undef LAW_SPRING_INPUTS
    if (SPRING) {
      MSTORE(c->hx + q, live, ox);
      MSTORE(c->hy + q, live, oy);
      MSTORE(c->hz + q, live, oz);
    }
    STORE(c->fx + q, ADD(MUL(fn, nx), ftx));
    STORE(c->fy + q, ADD(MUL(fn, ny), fty));
    STORE(c->fz + q, ADD(MUL(fn, nz), ftz));
    if (!ROLL) {
      STORE(c->tix + q, MUL(ri, tx));
      STORE(c->tiy + q, MUL(ri, ty));
      STORE(c->tiz + q, MUL(ri, tz));
      STORE(c->tjx + q, MUL(rj, tx));
      STORE(c->tjy + q, MUL(rj, ty));
      STORE(c->tjz + q, MUL(rj, tz));
    } else { /* the rolling part, the scalar one's body (contact/rolling.inc): +tr on i, -tr on j */
      const VD rstar = DIV(MUL(ri, rj), rs);
      const VD dwx = SUB(GI(qx), jqx), dwy = SUB(GI(qy), jqy), dwz = SUB(GI(qz), jqz);
      const VD RMU = TB(L_mu_r), RGR = TB(L_g_r);
#include "tumble/contact/rolling.inc"
      STORE(c->tix + q, ADD(MUL(ri, tx), trx));
      STORE(c->tiy + q, ADD(MUL(ri, ty), try_));
      STORE(c->tiz + q, ADD(MUL(ri, tz), trz));
      STORE(c->tjx + q, SUB(MUL(rj, tx), trx));
      STORE(c->tjy + q, SUB(MUL(rj, ty), try_));
      STORE(c->tjz + q, SUB(MUL(rj, tz), trz));
    }
    STORE(c->ratio + q, RATIO(delta, rs, live, top));
