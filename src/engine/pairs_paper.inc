/* The body of the paper's law's vector loop (engine/pairs.c, chunk_run), written once over the
 * vector width: tb_contact_kernel's operations in the same order (tests/test_golden.c), over the
 * operations that pairs.c defines for the build's width (VD, LD, GI, TB, MUL ... , PAPER_DIST for
 * the dead lanes' distance, STORE, LOAD_PQ, RATIO). Not a header: included inside the loop. */
    const VD ri = LD(c->kri), rj = LD(c->krj), rs = ADD(ri, rj);
    const VD dx = LD(c->kdx), dy = LD(c->kdy), dz = LD(c->kdz);
    const VD dist = PAPER_DIST(SQRT(LD(c->kr2)));
    const VD inv = DIV(one, dist), delta = SUB(rs, dist);
    const VD nx = MUL(dx, inv), ny = MUL(dy, inv), nz = MUL(dz, inv);
    VD jpx, jpy, jpz, jqx, jqy, jqz; /* the partners' predicted velocities and spins */
    LOAD_PQ(g->pq, vj, &jpx, &jpy, &jpz, &jqx, &jqy, &jqz);
    const VD vrx = SUB(GI(px), jpx), vry = SUB(GI(py), jpy), vrz = SUB(GI(pz), jpz);
    const VD cwx = ADD(MUL(ri, GI(qx)), MUL(rj, jqx)),
                  cwy = ADD(MUL(ri, GI(qy)), MUL(rj, jqy)),
                  cwz = ADD(MUL(ri, GI(qz)), MUL(rj, jqz));
    const VD sx = SUB(vrx, SUB(MUL(cwy, nz), MUL(cwz, ny)));
    const VD sy = SUB(vry, SUB(MUL(cwz, nx), MUL(cwx, nz)));
    const VD sz = SUB(vrz, SUB(MUL(cwx, ny), MUL(cwy, nx)));
    const VD vn = ADD(ADD(MUL(sx, nx), MUL(sy, ny)), MUL(sz, nz));
    /* max(a, 0) returns 0 for a NaN or -0 like fn > 0 ? fn : 0 */
    const VD fn = MAX(
        SUB(MUL(TB(Lk), delta), MUL(TB(Lgn), vn)),
        zero);
    const VD vsx = SUB(sx, MUL(vn, nx)), vsy = SUB(sy, MUL(vn, ny)),
                  vsz = SUB(sz, MUL(vn, nz));
    const VD vs = SQRT(ADD(ADD(MUL(vsx, vsx), MUL(vsy, vsy)), MUL(vsz, vsz)));
    const VD cap = MUL(TB(Lmu), fn),
                  visc = MUL(TB(Lgt), vs);
    const VM moving = GT(vs, zero);
    /* min(a, b) is a < b ? a : b */
    const VD fovs = MASKZ_DIV(moving, MIN(visc, cap),
                                             BLEND(moving, one, vs));
    STORE(c->fx + q, SUB(MUL(fn, nx), MUL(fovs, vsx)));
    STORE(c->fy + q, SUB(MUL(fn, ny), MUL(fovs, vsy)));
    STORE(c->fz + q, SUB(MUL(fn, nz), MUL(fovs, vsz)));
    const VD tx = MUL(fovs, SUB(MUL(ny, vsz), MUL(nz, vsy)));
    const VD ty = MUL(fovs, SUB(MUL(nz, vsx), MUL(nx, vsz)));
    const VD tz = MUL(fovs, SUB(MUL(nx, vsy), MUL(ny, vsx)));
    STORE(c->tix + q, MUL(ri, tx));
    STORE(c->tiy + q, MUL(ri, ty));
    STORE(c->tiz + q, MUL(ri, tz));
    STORE(c->tjx + q, MUL(rj, tx));
    STORE(c->tjy + q, MUL(rj, ty));
    STORE(c->tjz + q, MUL(rj, tz));
    STORE(c->ratio + q, RATIO(delta, rs, live, &top));
