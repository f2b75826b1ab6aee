/* The body of the general laws' vector loop (engine/pairs.c: general_avx512, general_avx2), written
 * once over the vector width: the compositions of contact/parts.h with the same operations in the
 * same order as the scalar parts (tests/test_contact_parts.c, tests/test_golden.c). The includer
 * defines, for its width: VD (a vector of doubles), VM (a mask), zero, one, sign, vdt and the
 * coefficient tables Lk ... Lgth; in the loop, live, q, vi, vj and the lane tables; and the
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
    /* the kinematics (tb_contact_kinematics) */
    const VD sd = SQRT(delta); /* as the scalar part: dead lanes NaN, unused */
    const VD qd = SQRT(sd);
    const VD sx = SUB(vrx, SUB(MUL(cwy, nz), MUL(cwz, ny)));
    const VD sy = SUB(vry, SUB(MUL(cwz, nx), MUL(cwx, nz)));
    const VD sz = SUB(vrz, SUB(MUL(cwx, ny), MUL(cwy, nx)));
    const VD vn = ADD(ADD(MUL(sx, nx), MUL(sy, ny)), MUL(sz, nz));
    const VD vsx = SUB(sx, MUL(vn, nx)), vsy = SUB(sy, MUL(vn, ny)),
                  vsz = SUB(sz, MUL(vn, nz));
    /* the normal part, clamped: max(a, 0) is a > 0 ? a : 0 (0 for a NaN or -0) */
    const VD fn =
        HERTZ ? MAX(SUB(MUL(MUL(TB(Lkh), sd), delta), MUL(MUL(TB(Lch), qd), vn)), zero)
              : MAX(SUB(MUL(TB(Lk), delta), MUL(TB(Lgn), vn)), zero);
    const VD cap = MUL(TB(Lmu), fn);
    VD ftx, fty, ftz;
    if (!SPRING) { /* the dashpot */
      const VD vs = SQRT(ADD(ADD(MUL(vsx, vsx), MUL(vsy, vsy)), MUL(vsz, vsz)));
      const VD visc = MUL(TB(Lgt), vs);
      const VM moving = GT(vs, zero);
      const VD fovs = MASKZ_DIV(moving, MIN(visc, cap),
                                               BLEND(moving, one, vs));
      ftx = MUL(NEG(fovs), vsx), fty = MUL(NEG(fovs), vsy), ftz = MUL(NEG(fovs), vsz);
    } else { /* the spring: Mindlin's with Hertz, else the constant one */
      const VD kt = HERTZ ? MUL(TB(Lkth), sd) : TB(Lkt);
      const VD gt = HERTZ ? MUL(TB(Lgth), qd) : TB(Lgts);
      const VD hx = LD(c->hx), hy = LD(c->hy), hz = LD(c->hz);
      const VD xn = ADD(ADD(MUL(hx, nx), MUL(hy, ny)), MUL(hz, nz));
      const VD old2 = ADD(ADD(MUL(hx, hx), MUL(hy, hy)), MUL(hz, hz));
      VD ex = SUB(hx, MUL(xn, nx)), ey = SUB(hy, MUL(xn, ny)), ez = SUB(hz, MUL(xn, nz));
      const VD new2 = ADD(ADD(MUL(ex, ex), MUL(ey, ey)), MUL(ez, ez));
      const VM turn = MAND(GT(new2, zero), NEQ(new2, old2));
      const VD r = BLEND(
          turn, one,
          SQRT(DIV(old2, BLEND(GT(new2, zero), one, new2))));
      ex = MUL(ex, r), ey = MUL(ey, r), ez = MUL(ez, r);
      const VD ur_x = SUB(GI(vx), GJ(vx)), ur_y = SUB(GI(vy), GJ(vy)),
                    ur_z = SUB(GI(vz), GJ(vz));
      const VD uwx = ADD(MUL(ri, GI(wx)), MUL(rj, GJ(wx))),
                    uwy = ADD(MUL(ri, GI(wy)), MUL(rj, GJ(wy))),
                    uwz = ADD(MUL(ri, GI(wz)), MUL(rj, GJ(wz)));
      const VD ux = SUB(ur_x, SUB(MUL(uwy, nz), MUL(uwz, ny)));
      const VD uy = SUB(ur_y, SUB(MUL(uwz, nx), MUL(uwx, nz)));
      const VD uz = SUB(ur_z, SUB(MUL(uwx, ny), MUL(uwy, nx)));
      const VD un = ADD(ADD(MUL(ux, nx), MUL(uy, ny)), MUL(uz, nz));
      ex = ADD(ex, MUL(vdt, SUB(ux, MUL(un, nx))));
      ey = ADD(ey, MUL(vdt, SUB(uy, MUL(un, ny))));
      ez = ADD(ez, MUL(vdt, SUB(uz, MUL(un, nz))));
      const VD nkt = NEG(kt);
      ftx = SUB(MUL(nkt, ex), MUL(gt, vsx));
      fty = SUB(MUL(nkt, ey), MUL(gt, vsy));
      ftz = SUB(MUL(nkt, ez), MUL(gt, vsz));
      const VD f2 = ADD(ADD(MUL(ftx, ftx), MUL(fty, fty)), MUL(ftz, ftz));
      const VD c2 = MUL(cap, cap);
      const VM slide = GT(f2, c2);
      const VD qq = BLEND(
          slide, one, DIV(cap, SQRT(BLEND(slide, one, f2))));
      ftx = MUL(ftx, qq), fty = MUL(fty, qq), ftz = MUL(ftz, qq);
      const VM pos = GT(kt, zero);
      const VD ik = MASKZ_DIV(pos, one, BLEND(pos, one, kt));
      const VD ox = BLEND(slide, ex, MUL(NEG(ADD(ftx, MUL(gt, vsx))), ik));
      const VD oy = BLEND(slide, ey, MUL(NEG(ADD(fty, MUL(gt, vsy))), ik));
      const VD oz = BLEND(slide, ez, MUL(NEG(ADD(ftz, MUL(gt, vsz))), ik));
      MSTORE(c->hx + q, live, ox);
      MSTORE(c->hy + q, live, oy);
      MSTORE(c->hz + q, live, oz);
    }
    STORE(c->fx + q, ADD(MUL(fn, nx), ftx));
    STORE(c->fy + q, ADD(MUL(fn, ny), fty));
    STORE(c->fz + q, ADD(MUL(fn, nz), ftz));
    const VD tx = SUB(MUL(fty, nz), MUL(ftz, ny));
    const VD ty = SUB(MUL(ftz, nx), MUL(ftx, nz));
    const VD tz = SUB(MUL(ftx, ny), MUL(fty, nx));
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
      const VD RMU = TB(Lmr), RGR = TB(Lgr);
#include "tumble/contact/rolling.inc"
      STORE(c->tix + q, ADD(MUL(ri, tx), trx));
      STORE(c->tiy + q, ADD(MUL(ri, ty), try_));
      STORE(c->tiz + q, ADD(MUL(ri, tz), trz));
      STORE(c->tjx + q, SUB(MUL(rj, tx), trx));
      STORE(c->tjy + q, SUB(MUL(rj, ty), try_));
      STORE(c->tjz + q, SUB(MUL(rj, tz), trz));
    }
    STORE(c->ratio + q, RATIO(delta, rs, live, top));
