/* Stand-alone loop (not built by CMake): the pair pass's force accumulation as it is (6 scalar adds
 * into 6 arrays per grain and contact) against per-grain force records of 8 doubles (two 8 x 8
 * transposes per 8 contacts, one vector add per grain and contact), in the pass's access pattern:
 * first grains in order, partners within a layer's reach. docs/performance.md ("Tried and left
 * out", 18 December) gives what it measured.
 *   gcc -O3 -march=native -ffp-contract=off -I include bench/micro/accumulate_aos.c -o /tmp/acc
 *   /tmp/acc 11932 400     (grains, partner offset of the next layer); /tmp/acc 556920 5000 */
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <time.h>
#include "tumble/engine/avx512.h"
#define N 12000
#define CH 512
static double now(){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec+1e-9*t.tv_nsec;}
int main(int argc,char**argv){
  int NG = argc>1?atoi(argv[1]):N; int LAY = argc>2?atoi(argv[2]):400;
  int M=0; int32_t *ci=malloc(4*NG*4), *cj=malloc(4*NG*4);
  srand(1);
  for(int i=0;i<NG;i++){int k=rand()%5; for(int a=0;a<k;a++){int off = (rand()%2)? 1+rand()%40 : LAY-40+rand()%80; int j=i+off; if(j<NG){ci[M]=i;cj[M]=j;M++;}}}
  printf("grains %d contacts %d (%.2f/grain)\n",NG,M,(double)M/NG);
  double *fx=aligned_alloc(64,8*NG*6); double *fy=fx+NG,*fz=fy+NG,*tx=fz+NG,*ty=tx+NG,*tz=ty+NG;
  double *f=aligned_alloc(64,64*(size_t)NG);
  memset(fx,0,8*NG*6); memset(f,0,64*(size_t)NG);
  /* chunk SoA per-contact values */
  double *cf=aligned_alloc(64,8*9*(size_t)M); for(size_t k=0;k<9*(size_t)M;k++) cf[k]=1e-3*(k%97);
  double *Fx=cf,*Fy=cf+M,*Fz=cf+2*M,*Tix=cf+3*M,*Tiy=cf+4*M,*Tiz=cf+5*M,*Tjx=cf+6*M,*Tjy=cf+7*M,*Tjz=cf+8*M;
  double *rec=aligned_alloc(64,2*64*CH);
  double best[3]={1e9,1e9,1e9};
  for(int rep=0;rep<30;rep++){
    double t0=now();
    for(int q0=0;q0<M;q0+=CH){int m=M-q0<CH?M-q0:CH;
      for(int q=q0;q<q0+m;q++){int i=ci[q],j=cj[q];
        fx[i]+=Fx[q];fy[i]+=Fy[q];fz[i]+=Fz[q];tx[i]+=Tix[q];ty[i]+=Tiy[q];tz[i]+=Tiz[q];
        fx[j]-=Fx[q];fy[j]-=Fy[q];fz[j]-=Fz[q];tx[j]+=Tjx[q];ty[j]+=Tjy[q];tz[j]+=Tjz[q];}}
    double t1=now();
    for(int q0=0;q0<M;q0+=CH){int m=M-q0<CH?M-q0:CH;
      for(int q=0;q<m;q+=8){ __m512d in[8],o[8]; const __m512d z=_mm512_setzero_pd();
        in[0]=_mm512_loadu_pd(Fx+q0+q);in[1]=_mm512_loadu_pd(Fy+q0+q);in[2]=_mm512_loadu_pd(Fz+q0+q);
        in[3]=_mm512_loadu_pd(Tix+q0+q);in[4]=_mm512_loadu_pd(Tiy+q0+q);in[5]=_mm512_loadu_pd(Tiz+q0+q);in[6]=z;in[7]=z;
        tb_transpose8_pd(in,o); for(int k=0;k<8;k++) _mm512_store_pd(rec+16*(q+k),o[k]);
        in[0]=_mm512_sub_pd(z,in[0]);in[1]=_mm512_sub_pd(z,in[1]);in[2]=_mm512_sub_pd(z,in[2]);
        in[3]=_mm512_loadu_pd(Tjx+q0+q);in[4]=_mm512_loadu_pd(Tjy+q0+q);in[5]=_mm512_loadu_pd(Tjz+q0+q);
        tb_transpose8_pd(in,o); for(int k=0;k<8;k++) _mm512_store_pd(rec+16*(q+k)+8,o[k]);}
      for(int q=0;q<m;q++){int i=ci[q0+q],j=cj[q0+q];
        double *a=f+8*(size_t)i,*b=f+8*(size_t)j;
        _mm512_store_pd(a,_mm512_add_pd(_mm512_load_pd(a),_mm512_load_pd(rec+16*q)));
        _mm512_store_pd(b,_mm512_add_pd(_mm512_load_pd(b),_mm512_load_pd(rec+16*q+8)));}}
    double t2=now();
    /* consumer: read AoS forces into 6 columns for 8 grains (sweep) and zero */
    double s=0; __m512d acc=_mm512_setzero_pd();
    for(int i=0;i+8<=NG;i+=8){__m512d in[8],o[8]; for(int k=0;k<8;k++){in[k]=_mm512_load_pd(f+8*(size_t)(i+k)); _mm512_store_pd(f+8*(size_t)(i+k),_mm512_setzero_pd());}
      tb_transpose8_pd(in,o); for(int k=0;k<6;k++) acc=_mm512_add_pd(acc,o[k]);}
    double t3=now(); s+=_mm512_reduce_add_pd(acc);
    if(t1-t0<best[0])best[0]=t1-t0; if(t2-t1<best[1])best[1]=t2-t1; if(t3-t2<best[2])best[2]=t3-t2;
    if(s==12345.)printf("x");
  }
  printf("scalar SoA 12 RMW: %.1f us (%.2f ns/contact)\nAoS 2 transposes + 2 vector RMW: %.1f us (%.2f ns/contact)\nsweep-side transpose+zero: %.1f us\n",best[0]*1e6,best[0]*1e9/M,best[1]*1e6,best[1]*1e9/M,best[2]*1e6);
}
