# The executor: the one vsplan-server that streams executions to robots over
# DDS (README, "Deployment"). Executions are few and long and hold state (the
# stream, the robot's "busy" lease, the feedback), so they run on a single
# replica, addressed by its own Service; planning stays on the planner
# replicas (deployment.yaml). A client plans on the planners and starts the
# execution here with the plan inline (POST /v1/executions with the body
# POST /v1/plans returned), so the executor needs nothing from any planner's
# store. `Recreate`: two executors must never stream to one robot at once.
# No PodDisruptionBudget: with one replica it would block every node drain;
# a drain aborts the running executions (the robots stop at their watchdog)
# and the client starts them again.
#
# Robots are DDS peers on the cell network (configmap.yaml lists them as
# unicast peers); a robot reaches the executor's pod, so the cell network
# must route to the pod network, or the executor runs with hostNetwork on a
# node of the cell.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: vsplan-executor
  labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: executor}
spec:
  replicas: 1
  strategy: {type: Recreate}
  selector:
    matchLabels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: executor}
  template:
    metadata:
      labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: executor}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      terminationGracePeriodSeconds: 30
      containers:
        - name: vsplan-server
          image: vsplan:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: VSPLAN_HOST, value: "0.0.0.0"}
            - {name: VSPLAN_PORT, value: "8080"}
            # It still plans (POST /v1/plans/{id}/executions needs a stored
            # plan), on one worker: the planners carry the planning load.
            - {name: VSPLAN_WORKERS, value: "1"}
            - {name: VSPLAN_WORKER_MEMORY_BYTES, value: "402653184"}
            - {name: VSPLAN_DDS_CONFIG, value: "env"}
            - {name: VSPLAN_DDS_DOMAIN, value: "0"}
            - {name: CYCLONEDDS_URI, value: "file:///etc/vsplan/dds/cyclonedds.xml"}
            - {name: VSPLAN_RATE_LIMIT_RPS, value: "20"}
            - {name: VSPLAN_RATE_LIMIT_BURST, value: "40"}
            - {name: VSPLAN_DRAIN_TIMEOUT_MS, value: "20000"}
            - name: VSPLAN_API_TOKEN
              valueFrom:
                secretKeyRef: {name: vsplan-api, key: token}
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {cpu: "1", memory: 768Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          volumeMounts:
            - {name: dds, mountPath: /etc/vsplan/dds, readOnly: true}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: dds
          configMap: {name: vsplan-dds}
        - name: tmp
          emptyDir: {medium: Memory, sizeLimit: 16Mi}
---
# Executions: POST /v1/executions, GET /v1/executions/{id}, cancel, plot.
apiVersion: v1
kind: Service
metadata:
  name: vsplan-executor
  labels: {app.kubernetes.io/name: vsplan}
spec:
  selector: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: executor}
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
