// The throughput of the N = 16 sweep alone: the eight groups of sweep16 (src/model/pass/x86_64/
// avx2.rs, as of 706542a) back to back on the same lanes, no locating, no dependence from one
// sweep to the next. gcc -O2 -mavx2 sweep.c -o sweep && ./sweep && ./sweep small
#include <stdio.h>
#include <time.h>
#include <immintrin.h>
#include <stdlib.h>
#define GROUP(o0,o1,o2,o3,k0,k1,k2,k3) \
 "vmulps " k0 "(%[g]), %[nd], %%ymm0\n vcvtps2dq %%ymm0,%%ymm0\n vpaddd " o0 "(%[l]),%%ymm0,%%ymm0\n vmovdqu %%ymm0," o0 "(%[l])\n vpsubd " o0 "(%[w]),%%ymm0,%%ymm1\n" \
 "vmulps " k1 "(%[g]), %[nd], %%ymm2\n vcvtps2dq %%ymm2,%%ymm2\n vpaddd " o1 "(%[l]),%%ymm2,%%ymm2\n vmovdqu %%ymm2," o1 "(%[l])\n vpsubd " o1 "(%[w]),%%ymm2,%%ymm3\n vpminsd %%ymm2,%%ymm0,%%ymm0\n vpmaxsd %%ymm3,%%ymm1,%%ymm1\n" \
 "vmulps " k2 "(%[g]), %[nd], %%ymm4\n vcvtps2dq %%ymm4,%%ymm4\n vpaddd " o2 "(%[l]),%%ymm4,%%ymm4\n vmovdqu %%ymm4," o2 "(%[l])\n vpsubd " o2 "(%[w]),%%ymm4,%%ymm5\n vpminsd %%ymm4,%%ymm0,%%ymm0\n vpmaxsd %%ymm5,%%ymm1,%%ymm1\n" \
 "vmulps " k3 "(%[g]), %[nd], %%ymm2\n vcvtps2dq %%ymm2,%%ymm2\n vpaddd " o3 "(%[l]),%%ymm2,%%ymm2\n vmovdqu %%ymm2," o3 "(%[l])\n vpsubd " o3 "(%[w]),%%ymm2,%%ymm3\n vpminsd %%ymm2,%%ymm0,%%ymm0\n vpmaxsd %%ymm3,%%ymm1,%%ymm1\n" \
 "vpcmpgtd %%ymm0, %%ymm8, %%ymm6\n vpminsd %%ymm0,%%ymm8,%%ymm8\n vpblendvb %%ymm6, %%ymm7, %%ymm9, %%ymm9\n" \
 "vpcmpgtd %%ymm10, %%ymm1, %%ymm6\n vpmaxsd %%ymm1,%%ymm10,%%ymm10\n vpblendvb %%ymm6, %%ymm7, %%ymm11, %%ymm11\n"
int main(int argc,char**argv){ int small=argc>1;
 int *l=aligned_alloc(64,1024), *w=aligned_alloc(64,1024); float *g=aligned_alloc(64,4*8192);
 for(int i=0;i<256;i++){l[i]=i;w[i]=2*i+1000;} for(int i=0;i<8192;i++) g[i]=(i%7)*0.001f;
 __m256 nd=_mm256_set1_ps(1.0f);
 long reps=20000000; struct timespec a,b;
 for(int t=0;t<3;t++){
 clock_gettime(CLOCK_MONOTONIC,&a);
 for(long r=0;r<reps;r++){ float *gp = g + (small ? ((r*37)&511) : ((r*37)&15)*512 ); 
  __asm__ volatile(
  GROUP("0","32","64","96","0","32","64","96")
  GROUP("128","160","192","224","128","160","192","224")
  GROUP("256","288","320","352","256","288","320","352")
  GROUP("384","416","448","480","384","416","448","480")
  GROUP("512","544","576","608","512","544","576","608")
  GROUP("640","672","704","736","640","672","704","736")
  GROUP("768","800","832","864","768","800","832","864")
  GROUP("896","928","960","992","896","928","960","992")
  : : [g]"r"(gp), [l]"r"(l), [w]"r"(w), [nd]"x"(nd) : "ymm0","ymm1","ymm2","ymm3","ymm4","ymm5","ymm6","ymm7","ymm8","ymm9","ymm10","ymm11","memory");
 }
 clock_gettime(CLOCK_MONOTONIC,&b);
 double s=(b.tv_sec-a.tv_sec)+(b.tv_nsec-a.tv_nsec)*1e-9; printf("%s %.1f ns/sweep = %.0f cycles at 3.15 GHz\n", small?"kernel runs in 4 kB, unaligned":"kernel runs of the 32 kB pre-shifted table, aligned", s*1e9/reps, s*1e9/reps*3.15);}
 return 0;}
