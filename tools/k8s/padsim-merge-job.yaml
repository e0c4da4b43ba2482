# The merge of tools/k8s/padsim-indexed-job.yaml's shards, once that Job is complete: every
# shard into /out/all, the folder the whole batch would have written on one machine (the same
# summary files, byte for byte). It fails, as the batch would, if a run failed.
apiVersion: batch/v1
kind: Job
metadata:
  name: padsim-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: padsim
          image: padsim:latest
          command: ["sh", "-c", "padsim merge /out/shard-* -o /out/all"]
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: padsim-out
