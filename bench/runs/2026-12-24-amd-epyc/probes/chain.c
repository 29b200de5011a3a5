// Does a second, independent chain of (sweep -> locate -> next sweep) fill the first's latency?
// One chain: the sweep of sweep.c, a locating tail (a reduction, a reload of the lanes, a mask, a
// bit scan) whose cell picks the next sweep's kernel run and amplitude. Two chains: both sweeps,
// then both tails (-DIN_TURN: sweep, tail, sweep, tail). -DSCALAR_STORES writes the slipping
// cell's lane and width as scalars before each sweep, as the engine does.
// gcc -O2 -mavx2 [-DIN_TURN] [-DSCALAR_STORES] chain.c -o chain && ./chain
#include <stdio.h>
#include <time.h>
#include <immintrin.h>
#include <stdlib.h>
#define GROUP(o0,o1,o2,o3) \
 "vmulps " o0 "(%[g]), %[nd], %%ymm0\n vcvtps2dq %%ymm0,%%ymm0\n vpaddd " o0 "(%[l]),%%ymm0,%%ymm0\n vmovdqu %%ymm0," o0 "(%[l])\n vpsubd " o0 "(%[w]),%%ymm0,%%ymm1\n" \
 "vmulps " o1 "(%[g]), %[nd], %%ymm2\n vcvtps2dq %%ymm2,%%ymm2\n vpaddd " o1 "(%[l]),%%ymm2,%%ymm2\n vmovdqu %%ymm2," o1 "(%[l])\n vpsubd " o1 "(%[w]),%%ymm2,%%ymm3\n vpminsd %%ymm2,%%ymm0,%%ymm0\n vpmaxsd %%ymm3,%%ymm1,%%ymm1\n" \
 "vmulps " o2 "(%[g]), %[nd], %%ymm4\n vcvtps2dq %%ymm4,%%ymm4\n vpaddd " o2 "(%[l]),%%ymm4,%%ymm4\n vmovdqu %%ymm4," o2 "(%[l])\n vpsubd " o2 "(%[w]),%%ymm4,%%ymm5\n vpminsd %%ymm4,%%ymm0,%%ymm0\n vpmaxsd %%ymm5,%%ymm1,%%ymm1\n" \
 "vmulps " o3 "(%[g]), %[nd], %%ymm2\n vcvtps2dq %%ymm2,%%ymm2\n vpaddd " o3 "(%[l]),%%ymm2,%%ymm2\n vmovdqu %%ymm2," o3 "(%[l])\n vpsubd " o3 "(%[w]),%%ymm2,%%ymm3\n vpminsd %%ymm2,%%ymm0,%%ymm0\n vpmaxsd %%ymm3,%%ymm1,%%ymm1\n" \
 "vpcmpgtd %%ymm0, %%ymm8, %%ymm6\n vpminsd %%ymm0,%%ymm8,%%ymm8\n vpblendvb %%ymm6, %%ymm7, %%ymm9, %%ymm9\n" \
 "vpcmpgtd %%ymm10, %%ymm1, %%ymm6\n vpmaxsd %%ymm1,%%ymm10,%%ymm10\n vpblendvb %%ymm6, %%ymm7, %%ymm11, %%ymm11\n"
#define SWEEP GROUP("0","32","64","96") GROUP("128","160","192","224") GROUP("256","288","320","352") GROUP("384","416","448","480") \
  GROUP("512","544","576","608") GROUP("640","672","704","736") GROUP("768","800","832","864") GROUP("896","928","960","992")
typedef struct { int *l, *w; float *d; long j; } glass;
static inline __m256i sweep(glass *s, float *g, __m256 nd) {
  __m256i ma = _mm256_set1_epi32(0x7fffffff), ia = _mm256_setzero_si256();
  register __m256i m8 __asm__("ymm8") = ma; register __m256i m9 __asm__("ymm9") = ia;
  register __m256i m10 __asm__("ymm10") = ma; register __m256i m11 __asm__("ymm11") = ia;
  register __m256i m7 __asm__("ymm7") = _mm256_set1_epi32(32);
  __asm__ volatile(SWEEP : "+x"(m8),"+x"(m9),"+x"(m10),"+x"(m11) : [g]"r"(g), [l]"r"(s->l), [w]"r"(s->w), [nd]"x"(nd), "x"(m7) : "ymm0","ymm1","ymm2","ymm3","ymm4","ymm5","ymm6","memory");
  return _mm256_xor_si256(_mm256_add_epi32(m8, m9), _mm256_add_epi32(m10,m11));
}
// A locate-like dependent tail: a reduction, a reload from the lanes, a mask, a bit scan.
static inline long locate(glass *s, __m256i v) {
  __m256i k = _mm256_min_epi32(v, _mm256_permute2x128_si256(v, v, 1));
  k = _mm256_min_epi32(k, _mm256_shuffle_epi32(k, 0x4e));
  k = _mm256_min_epi32(k, _mm256_shuffle_epi32(k, 0xb1));
  long at = (_mm_cvtsi128_si32(_mm256_castsi256_si128(k)) & 7) * 32;
  __m256i x = _mm256_loadu_si256((__m256i*)(s->l + at));
  unsigned m = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(x, k)));
  return (at + __builtin_ctz(m | 0x100)) & 255;
}
int main(){
  float *g = aligned_alloc(64, 4*8192); for (int i=0;i<8192;i++) g[i] = ((i*7919)%13-6)*1e-3f;
  glass a, b; glass *gs[2] = {&a, &b};
  for (int q=0;q<2;q++){ glass *s=gs[q]; s->l=aligned_alloc(64,1024); s->w=aligned_alloc(64,1024); s->d=aligned_alloc(64,1024);
    for(int i=0;i<256;i++){s->l[i]=(i*37+q)%512; s->w[i]=4000; s->d[i]=(i%5)-2.0f;} s->j=q; }
  long reps = 10000000; struct timespec t0,t1;
  for (int t=0;t<3;t++){
    clock_gettime(CLOCK_MONOTONIC,&t0);
    for (long r=0;r<reps;r++){ glass *s=&a;
#ifdef SCALAR_STORES
      s->l[s->j] += 3; s->w[s->j] ^= 1;
#endif
      __m256i v = sweep(s, g + (s->j&15)*512 + (s->j>>4)*16, _mm256_set1_ps(s->d[s->j])); s->j = locate(s, v); }
    clock_gettime(CLOCK_MONOTONIC,&t1);
    double one=((t1.tv_sec-t0.tv_sec)+(t1.tv_nsec-t0.tv_nsec)*1e-9)*1e9/reps;
    clock_gettime(CLOCK_MONOTONIC,&t0);
    for (long r=0;r<reps/2;r++){
#ifdef SCALAR_STORES
      a.l[a.j] += 3; a.w[a.j] ^= 1;
#endif
      __m256i va = sweep(&a, g + (a.j&15)*512 + (a.j>>4)*16, _mm256_set1_ps(a.d[a.j]));
#ifdef IN_TURN
      a.j = locate(&a, va);
#endif
#ifdef SCALAR_STORES
      b.l[b.j] += 3; b.w[b.j] ^= 1;
#endif
      __m256i vb = sweep(&b, g + (b.j&15)*512 + (b.j>>4)*16, _mm256_set1_ps(b.d[b.j]));
#ifndef IN_TURN
      a.j = locate(&a, va);
#endif
      b.j = locate(&b, vb); }
    clock_gettime(CLOCK_MONOTONIC,&t1);
    double two=((t1.tv_sec-t0.tv_sec)+(t1.tv_nsec-t0.tv_nsec)*1e-9)*1e9/reps;
    printf("one chain %.1f ns per sweep, two chains %.1f ns per sweep (%.2fx)\n", one, two, one/two);
  }
  return (int)(a.j+b.j)&1;
}
